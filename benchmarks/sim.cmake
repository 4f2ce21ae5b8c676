marblebot_benchmark(sim_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sim_bench.cpp
  LIBS marblebot::sim marblebot::map marblebot::mission)
