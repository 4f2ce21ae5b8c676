# marblebot_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One static library per module: marblebot_<name>, public headers in include/marblebot/<name>/.
function(marblebot_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(marblebot_${name} STATIC ${ARG_SOURCES})
  add_library(marblebot::${name} ALIAS marblebot_${name})
  target_include_directories(marblebot_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(marblebot_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

# marblebot_test(NAME SOURCES ... LIBS ...): a GoogleTest program registered with ctest.
function(marblebot_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    MARBLEBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MARBLEBOT_BINARY="$<TARGET_FILE:marblebot>")
  include(GoogleTest)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
