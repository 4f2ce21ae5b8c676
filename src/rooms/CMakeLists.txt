# rooms (issue #3): decomposition, nodes, coverage, room graph, route ordering.
marblebot_module(rooms
  SOURCES decomposition.cpp visibility.cpp route.cpp
  PUBLIC_DEPS marblebot::core marblebot::map
  PRIVATE_DEPS marblebot_opencv)
