# learning module: road maps, the seed's reward scheme, exact DP vs brute force, Q-learning
# (the qlearn subcommands run as a user would are in tests/app).
marblebot_test(learning_road_map_test SOURCES road_map_test.cpp LIBS marblebot::learning)
marblebot_test(learning_marble_game_test SOURCES marble_game_test.cpp LIBS marblebot::learning)
marblebot_test(learning_optimal_policy_test SOURCES optimal_policy_test.cpp
               LIBS marblebot::learning)
marblebot_test(learning_q_learning_test SOURCES q_learning_test.cpp LIBS marblebot::learning)
