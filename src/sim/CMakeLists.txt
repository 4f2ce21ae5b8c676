# The simulator: the only library that links Box2D.
marblebot_module(sim
  SOURCES simulator.cpp wall_builder.cpp marble_spawner.cpp camera_renderer.cpp camera_effects.cpp
          world_changes.cpp people.cpp
  PUBLIC_DEPS marblebot::core marblebot::map marblebot::motor
  PRIVATE_DEPS box2d::box2d marblebot_opencv)
