marblebot_test(marble_detector_test SOURCES marble_detector_test.cpp
  LIBS marblebot::vision marblebot::sim marblebot::map)
marblebot_test(marble_map_test SOURCES marble_map_test.cpp
  LIBS marblebot::vision marblebot::sim marblebot::map)
marblebot_test(calibration_test SOURCES calibration_test.cpp
  LIBS marblebot::vision marblebot::sim marblebot::map marblebot_opencv)
marblebot_test(marble_detector_distractors_test SOURCES marble_detector_distractors_test.cpp
  LIBS marblebot::vision marblebot::sim marblebot::map)
