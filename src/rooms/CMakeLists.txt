# rooms (issue #3): decomposition, nodes, coverage, room graph, route ordering, rooms.png.
marblebot_module(rooms
  SOURCES decomposition.cpp visibility.cpp route.cpp rooms_image.cpp
  PUBLIC_DEPS marblebot::core marblebot::map
  PRIVATE_DEPS marblebot_opencv)
