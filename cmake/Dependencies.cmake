# Third-party libraries, all from Debian 12 packages (tools/install-deps installs them).
# See ../shared/DEPENDENCIES.md for the quirks behind these lines.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio highgui)
find_package(box2d 2.4 REQUIRED CONFIG)
find_package(SUNDIALS 6 REQUIRED CONFIG COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(spdlog REQUIRED CONFIG)
find_package(Threads REQUIRED)
if(MARBLEBOT_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
endif()
if(MARBLEBOT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED CONFIG)
endif()

# OpenCV has no imported target in this version; wrap it so its headers are SYSTEM.
if(NOT TARGET marblebot_opencv)
  add_library(marblebot_opencv INTERFACE)
  target_include_directories(marblebot_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(marblebot_opencv INTERFACE ${OpenCV_LIBS})
endif()
