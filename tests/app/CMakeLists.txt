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
# Issue #17: hostile but fair input, outputs that survive failures, Ctrl-C in every long command.
find_package(ZLIB REQUIRED)
marblebot_test(reliability_scenario_test SOURCES reliability_scenario_test.cpp
               LIBS nlohmann_json::nlohmann_json ZLIB::ZLIB LABELS scenario)
add_dependencies(reliability_scenario_test marblebot)
# sweep, report and the evals that are predefined sweeps, as a user runs them (issue #15).
marblebot_test(sweep_scenario_test SOURCES sweep_scenario_test.cpp
               LIBS nlohmann_json::nlohmann_json LABELS scenario)
add_dependencies(sweep_scenario_test marblebot)
# localize: a run's CARMEN log through the particle filter again (issue #19, item 3).
marblebot_test(localize_scenario_test SOURCES localize_scenario_test.cpp
               LIBS nlohmann_json::nlohmann_json LABELS scenario)
add_dependencies(localize_scenario_test marblebot)
