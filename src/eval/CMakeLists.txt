# Experiments, their metrics, acceptance bounds and tables (evaluation: reads ground truth
# through the runner's episodes). Every source file in this folder belongs to the library.
file(GLOB eval_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
marblebot_module(eval
  SOURCES ${eval_sources}
  PUBLIC_DEPS marblebot::core marblebot::map marblebot::report marblebot::runner
              marblebot::vision marblebot::planning marblebot::localization
  PRIVATE_DEPS marblebot::sim marblebot::mission marblebot::control
               marblebot::avoidance marblebot::rooms marblebot::learning
               nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(marblebot_eval PRIVATE MARBLEBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
