add_executable(marblebot main.cpp)
set_target_properties(marblebot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
