marblebot_test(open_loop_test SOURCES open_loop_test.cpp LIBS marblebot::control marblebot::sim)
marblebot_test(path_follower_test SOURCES path_follower_test.cpp
  LIBS marblebot::control marblebot::sim marblebot::map)
marblebot_test(wander_test SOURCES wander_test.cpp LIBS marblebot::mission)
