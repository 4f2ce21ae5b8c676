# map module: loader (PNG / map_server YAML), grid transforms, distance field, raster helpers.
marblebot_test(occupancy_grid_test SOURCES occupancy_grid_test.cpp LIBS marblebot::map)
marblebot_test(map_loader_test SOURCES map_loader_test.cpp LIBS marblebot::map marblebot_opencv)
marblebot_test(distance_field_test SOURCES distance_field_test.cpp LIBS marblebot::map)
marblebot_test(raster_test SOURCES raster_test.cpp LIBS marblebot::map)
