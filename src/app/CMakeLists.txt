# The marblebot executable (build/marblebot): a thin CLI over the module libraries. Each
# subcommand lives in its own *_command.cpp (see subcommand.h).
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(marblebot ${app_sources})
set_target_properties(marblebot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(marblebot PRIVATE marblebot::runner marblebot::report marblebot::map
                                        marblebot::core CLI11::CLI11)
# Module libraries that exist in this tree (each issue adds its own).
foreach(module IN LISTS MARBLEBOT_OPTIONAL_MODULES)
  if(TARGET marblebot_${module})
    target_link_libraries(marblebot PRIVATE marblebot_${module})
  endif()
endforeach()
target_compile_definitions(marblebot PRIVATE MARBLEBOT_VERSION="${PROJECT_VERSION}"
                                             MARBLEBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
