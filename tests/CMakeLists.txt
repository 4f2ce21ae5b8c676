# One folder per module; scenario tests run the real binary on small maps (maps/fixtures).
add_subdirectory(core)
add_subdirectory(map)
add_subdirectory(motor)
add_subdirectory(sim)
add_subdirectory(mission)
add_subdirectory(app)
add_subdirectory(tools)
