# map module: distance field construction and grid ray casting.
marblebot_benchmark(map_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/map_bench.cpp LIBS marblebot::map)
