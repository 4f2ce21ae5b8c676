# learning module: road-map marble game (seed section 6), tabular Q-learning, exact DP reference.
marblebot_module(learning
  SOURCES road_map.cpp marble_game.cpp optimal_policy.cpp q_learning.cpp route.cpp
  PUBLIC_DEPS marblebot::core
  PRIVATE_DEPS yaml-cpp)
