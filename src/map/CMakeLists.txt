marblebot_module(map
  SOURCES occupancy_grid.cpp map_loader.cpp distance_field.cpp raster.cpp doorways.cpp
  PUBLIC_DEPS marblebot::core
  PRIVATE_DEPS marblebot_opencv yaml-cpp)
