# localization module: one filter update (motion + likelihood field + resampling) by particles.
marblebot_benchmark(localization_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/localization_bench.cpp
                    LIBS marblebot::localization marblebot::map)
