marblebot_test(open_loop_test SOURCES open_loop_test.cpp LIBS marblebot::control marblebot::sim)
marblebot_test(path_follower_test SOURCES path_follower_test.cpp
  LIBS marblebot::control marblebot::sim marblebot::map)
