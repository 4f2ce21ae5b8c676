# One folder per module; scenario tests run the real binary on small maps (maps/fixtures).
foreach(module IN ITEMS core map motor sim ${MARBLEBOT_ROBOT_STACK} runner eval app tools python)
  add_subdirectory(${module})
endforeach()
