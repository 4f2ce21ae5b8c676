marblebot_module(core
  SOURCES error.cpp random.cpp config.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp spdlog::spdlog)
