marblebot_module(motor
  SOURCES dc_motor.cpp
  PUBLIC_DEPS marblebot::core
  PRIVATE_DEPS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
