cmake_minimum_required(VERSION 3.25)
project(marblebot VERSION 0.1.0 LANGUAGES CXX)

# marblebot: one executable, one library per module (see README.md and ../shared/DESIGN.md).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MARBLEBOT_BUILD_TESTS "Build the test suite" ON)
option(MARBLEBOT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MARBLEBOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MARBLEBOT_FUZZ "Build the libFuzzer targets (clang; preset fuzz, tools/fuzz)" OFF)
# The Python module (src/python) links the static module libraries into a shared extension,
# so every library is position-independent.
option(MARBLEBOT_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# -fPIC lets GCC assume our global functions may be interposed, which stops it inlining them;
# nothing interposes them, so keep the code it makes without -fPIC.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()
if(MARBLEBOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MARBLEBOT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MARBLEBOT_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)
include(cmake/MarblebotModule.cmake)
include(cmake/RobotStackRule.cmake)

# Where the committed maps and config live; tests and the app find them through these.
set(MARBLEBOT_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

# One library per module (DESIGN.md). The simulator's side: sim (with the motor model).
add_subdirectory(src/core)
add_subdirectory(src/map)
add_subdirectory(src/motor)
add_subdirectory(src/sim)
# The robot stack: never includes a sim header nor links sim (cmake/RobotStackRule.cmake).
set(MARBLEBOT_ROBOT_STACK control avoidance localization rooms planning learning vision mission)
foreach(module IN LISTS MARBLEBOT_ROBOT_STACK)
  add_subdirectory(src/${module})
endforeach()
# Reports, the episode, the experiments and the command line.
add_subdirectory(src/report)
add_subdirectory(src/runner)
add_subdirectory(src/eval)
add_subdirectory(src/app)
marblebot_enforce_robot_stack_rule(${MARBLEBOT_ROBOT_STACK})
# The Python module: built by default when pybind11 and the Python headers are found
# (tools/install-deps installs them); not under the sanitizers (an ASan-instrumented extension
# needs libasan preloaded into the interpreter), where the Python tests report as skipped.
set(MARBLEBOT_PYTHON_MODULE OFF)
if(MARBLEBOT_BUILD_PYTHON AND NOT MARBLEBOT_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.10 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(MARBLEBOT_PYTHON_MODULE ON)
    add_subdirectory(src/python)
  else()
    message(STATUS "marblebot: pybind11 or the Python headers not found: the Python module is "
                   "not built (tools/install-deps installs pybind11-dev python3-dev)")
  endif()
endif()
add_subdirectory(tools/mapgen)

if(MARBLEBOT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MARBLEBOT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(MARBLEBOT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
