# One folder per module; scenario tests run the real binary on small maps (maps/fixtures).
foreach(module IN ITEMS core map motor sim ${MARBLEBOT_ROBOT_STACK} report runner eval app tools python)
  add_subdirectory(${module})
endforeach()
# The fuzz targets' corpora (seeds and findings, tests/fuzz/<target>/) replayed with this build;
# the fuzzing itself is tools/fuzz (preset fuzz).
include(fuzz/targets.cmake)
foreach(target IN LISTS MARBLEBOT_FUZZ_TARGETS)
  add_executable(fuzz_replay_${target} fuzz/fuzz_${target}.cpp fuzz/replay_main.cpp)
  marblebot_fuzz_link(fuzz_replay_${target} ${target})
  add_test(NAME fuzz_replay_${target}
           COMMAND fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${target})
  set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS fuzz ENVIRONMENT
                       "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/lsan.supp")
endforeach()
