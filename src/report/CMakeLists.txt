# Run reports (may read ground truth, handed over as plain records), the charts of the
# experiments and rooms.png (the robot-stack modules draw no charts).
marblebot_module(report
  SOURCES output_directory.cpp run_report.cpp overview.cpp live_view.cpp drawing.cpp charts.cpp
          rooms_image.cpp
  PUBLIC_DEPS marblebot::core marblebot::map marblebot::rooms marblebot::learning
  PRIVATE_DEPS marblebot_opencv nlohmann_json::nlohmann_json)
