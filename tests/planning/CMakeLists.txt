# planning module: OMPL paths keep the clearance (dense check on the distance field).
marblebot_test(path_planner_test SOURCES path_planner_test.cpp
  LIBS marblebot::planning marblebot::rooms marblebot::map)
