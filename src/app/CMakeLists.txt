# The marblebot executable (build/marblebot): a thin CLI over the module libraries. Each
# subcommand lives in its own *_command.cpp (see subcommand.h). It links what it includes.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(marblebot ${app_sources})
set_target_properties(marblebot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(marblebot PRIVATE marblebot::eval marblebot::runner marblebot::report
  marblebot::mission marblebot::vision marblebot::localization marblebot::learning
  marblebot::rooms marblebot::planning marblebot::control marblebot::avoidance marblebot::sim
  marblebot::map marblebot::core CLI11::CLI11)
target_compile_definitions(marblebot PRIVATE MARBLEBOT_VERSION="${PROJECT_VERSION}"
                                             MARBLEBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
