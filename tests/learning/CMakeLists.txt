# learning module: road maps, the seed's reward scheme, exact DP vs brute force, Q-learning,
# and the qlearn / eval qlearning subcommands run as a user would.
marblebot_test(learning_road_map_test SOURCES road_map_test.cpp LIBS marblebot::learning)
marblebot_test(learning_marble_game_test SOURCES marble_game_test.cpp LIBS marblebot::learning)
marblebot_test(learning_optimal_policy_test SOURCES optimal_policy_test.cpp
               LIBS marblebot::learning)
marblebot_test(learning_q_learning_test SOURCES q_learning_test.cpp LIBS marblebot::learning)
marblebot_test(learning_qlearn_cli_test SOURCES qlearn_cli_test.cpp
               LIBS nlohmann_json::nlohmann_json LABELS scenario)
add_dependencies(learning_qlearn_cli_test marblebot)
