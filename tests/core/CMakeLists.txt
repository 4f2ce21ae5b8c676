marblebot_test(random_test SOURCES random_test.cpp LIBS marblebot::core)
marblebot_test(config_test SOURCES config_test.cpp LIBS marblebot::core)
marblebot_test(pose_test SOURCES pose_test.cpp LIBS marblebot::core)
