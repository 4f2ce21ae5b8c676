# The episode: a golden run whose outputs' hash is checked in (Box2D's determinism test in
# the manner of), and the episode's own contract.
marblebot_test(golden_run_test SOURCES golden_run_test.cpp
  LIBS marblebot::runner marblebot::mission marblebot::map marblebot::core
       nlohmann_json::nlohmann_json)
marblebot_test(agent_env_test SOURCES agent_env_test.cpp
  LIBS marblebot::runner marblebot::map marblebot::core)
marblebot_test(episode_people_test SOURCES episode_people_test.cpp
  LIBS marblebot::runner marblebot::sim marblebot::map marblebot::core)
marblebot_test(door_sightings_test SOURCES door_sightings_test.cpp
  LIBS marblebot::runner marblebot::map marblebot::core)
