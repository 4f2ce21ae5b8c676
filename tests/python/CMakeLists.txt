# The Python module's tests (pytest, Debian's python3-pytest), one ctest per file so that
# `ctest -j2` runs them side by side; the examples run from test_examples.py. Without the
# module (the sanitizer presets, or pybind11 missing) one test says why and is skipped.
if(NOT MARBLEBOT_PYTHON_MODULE)
  if(MARBLEBOT_SANITIZE)
    set(why "not built under the sanitizers (an ASan extension needs libasan preloaded into python3); tools/test release runs them")
  else()
    set(why "the Python module was not built (pybind11-dev or python3-dev missing: tools/install-deps)")
  endif()
  add_test(NAME python_tests_skipped COMMAND sh -c "echo 'Python tests skipped: ${why}'; exit 77")
  set_tests_properties(python_tests_skipped PROPERTIES SKIP_RETURN_CODE 77)
  return()
endif()
file(GLOB test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file IN LISTS test_files)
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python_${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(python_${name} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MARBLEBOT_SOURCE_DIR=${PROJECT_SOURCE_DIR};MARBLEBOT_BINARY_DIR=${PROJECT_BINARY_DIR};MARBLEBOT_CMAKE=${CMAKE_COMMAND}"
    LABELS python)
endforeach()
