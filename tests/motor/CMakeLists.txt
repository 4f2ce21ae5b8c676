marblebot_test(dc_motor_test SOURCES dc_motor_test.cpp LIBS marblebot::motor Eigen3::Eigen)
