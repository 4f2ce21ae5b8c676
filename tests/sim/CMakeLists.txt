marblebot_test(wall_builder_test SOURCES wall_builder_test.cpp LIBS marblebot::sim)
target_include_directories(wall_builder_test PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)
marblebot_test(simulator_test SOURCES simulator_test.cpp LIBS marblebot::sim marblebot::map Eigen3::Eigen)
marblebot_test(lidar_test SOURCES lidar_test.cpp LIBS marblebot::sim marblebot::map)
marblebot_test(camera_renderer_test SOURCES camera_renderer_test.cpp
  LIBS marblebot::sim marblebot::map marblebot_opencv)
marblebot_test(world_changes_test SOURCES world_changes_test.cpp LIBS marblebot::sim marblebot::map)
marblebot_test(scene_objects_test SOURCES scene_objects_test.cpp
  LIBS marblebot::sim marblebot::map marblebot_opencv)
marblebot_test(camera_effects_test SOURCES camera_effects_test.cpp LIBS marblebot::sim)
marblebot_test(people_test SOURCES people_test.cpp LIBS marblebot::sim marblebot::map)
marblebot_test(glass_test SOURCES glass_test.cpp LIBS marblebot::sim marblebot::map)
