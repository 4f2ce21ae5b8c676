# Fuzzy avoidance per scan: sector extraction and engine.process() (issue #4 acceptance 4: <= 20 us).
marblebot_benchmark(avoidance_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/avoidance_bench.cpp
  LIBS marblebot::avoidance)
