# tools: the map generator reproduces the committed maps, and those maps are usable.
marblebot_test(mapgen_test SOURCES mapgen_test.cpp LIBS marblebot_opencv)
add_dependencies(mapgen_test marblebot-mapgen)
target_compile_definitions(mapgen_test PRIVATE MAPGEN_BINARY="$<TARGET_FILE:marblebot-mapgen>")
