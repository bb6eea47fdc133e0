pomeseg_engine_module(devices
  SOURCES session_camera.cpp simulated_camera.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::session pomeseg::sim pomeseg::robot)
