# Scenario tests: run the real `marblebot` binary on small maps and check the user-facing
# contract of DESIGN.md (exit codes, stderr, the files in --out, determinism, Ctrl-C).
marblebot_test(run_scenario_test SOURCES run_scenario_test.cpp
               LIBS marblebot_opencv nlohmann_json::nlohmann_json
               LABELS scenario)
add_dependencies(run_scenario_test marblebot marblebot-mapgen)
target_compile_definitions(run_scenario_test PRIVATE
                           MARBLEBOT_MAPGEN="$<TARGET_FILE:marblebot-mapgen>")
# qlearn and eval qlearning run as a user would.
marblebot_test(qlearn_cli_test SOURCES qlearn_cli_test.cpp
               LIBS nlohmann_json::nlohmann_json LABELS scenario)
add_dependencies(qlearn_cli_test marblebot)
