# Run reports (may read ground truth, handed over as plain records).
marblebot_module(report
  SOURCES output_directory.cpp run_report.cpp overview.cpp live_view.cpp
  PUBLIC_DEPS marblebot::core marblebot::map
  PRIVATE_DEPS marblebot_opencv nlohmann_json::nlohmann_json)
