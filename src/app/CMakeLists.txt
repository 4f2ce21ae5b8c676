# The marblebot executable (build/marblebot): a thin CLI over the module libraries.
add_executable(marblebot main.cpp commands.cpp run_command.cpp cli_common.cpp)
set_target_properties(marblebot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(marblebot PRIVATE marblebot::runner marblebot::map marblebot::core CLI11::CLI11)
target_compile_definitions(marblebot PRIVATE MARBLEBOT_VERSION="${PROJECT_VERSION}"
                                             MARBLEBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
