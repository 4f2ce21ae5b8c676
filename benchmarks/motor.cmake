# Motor integration cost per 10 ms tick under the command patterns the simulator sees.
marblebot_benchmark(motor_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/motor_bench.cpp LIBS marblebot::motor)
