# learning module: Q-update rate, exact DP on the bigworld road map, Q table memory.
marblebot_benchmark(learning_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/learning_bench.cpp
                    LIBS marblebot::learning)
