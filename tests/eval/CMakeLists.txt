# One test program per *_test.cpp in this folder, each linked with the eval library.
file(GLOB eval_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source IN LISTS eval_tests)
  get_filename_component(test_name ${test_source} NAME_WE)
  marblebot_test(${test_name} SOURCES ${test_source} LIBS marblebot::eval)
endforeach()
