# marblebot-mapgen (build/marblebot-mapgen): writes the committed maps under maps/
# (see tools/mapgen/README.md). Stand-alone on purpose: it links OpenCV only, no marblebot
# library.
add_executable(marblebot-mapgen
  mapgen.cpp
  maps.cpp
  render.cpp)
set_target_properties(marblebot-mapgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(marblebot-mapgen PRIVATE marblebot_opencv)
