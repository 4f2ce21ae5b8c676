# marblebot-mapgen (build/marblebot-mapgen): writes the committed maps under maps/, random office
# plans and scan-like renderings (see tools/mapgen/README.md). Stand-alone on purpose: it links
# OpenCV only, no marblebot library.
add_executable(marblebot-mapgen
  mapgen.cpp
  maps.cpp
  render.cpp
  grid_map.cpp
  clearance.cpp
  office.cpp
  office_layout.cpp
  office_doors.cpp
  office_furniture.cpp
  office_render.cpp
  scan.cpp
  scan_artifacts.cpp)
set_target_properties(marblebot-mapgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(marblebot-mapgen PRIVATE marblebot_opencv)
