# Marble vision (robot stack: never links marblebot::sim): undistort, Hough detection,
# range/bearing, marble map (Ceres).
find_package(Ceres 2.1 REQUIRED CONFIG)
marblebot_module(vision
  SOURCES marble_detector.cpp marble_map.cpp marble_vision.cpp calibration.cpp
  PUBLIC_DEPS marblebot::core marblebot::map
  PRIVATE_DEPS marblebot_opencv Ceres::ceres)
