# mission module: the wander behaviours, and the mission's phase machine on synthetic beliefs,
# scans and marble maps (no simulator).
marblebot_test(wander_test SOURCES wander_test.cpp LIBS marblebot::mission)
marblebot_test(mission_test SOURCES mission_test.cpp
  LIBS marblebot::mission marblebot::vision marblebot::map)
