# The robot's behaviour. Robot stack: never links sim (only its plain sensor headers).
marblebot_module(mission
  SOURCES wander.cpp
  PUBLIC_DEPS marblebot::core)
