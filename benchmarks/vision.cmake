# Camera renderer (sim) frames per second and marble detection + range per frame (vision).
marblebot_benchmark(vision_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/vision_bench.cpp
  LIBS marblebot::vision marblebot::sim marblebot::map marblebot_opencv)
