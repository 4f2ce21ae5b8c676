marblebot_test(lidar_sectors_test SOURCES lidar_sectors_test.cpp LIBS marblebot::avoidance)
marblebot_test(fuzzy_avoidance_test SOURCES fuzzy_avoidance_test.cpp
  LIBS marblebot::avoidance marblebot::sim marblebot::map)
marblebot_test(avoidance_gate_test SOURCES avoidance_gate_test.cpp
  LIBS marblebot::avoidance marblebot::map)
