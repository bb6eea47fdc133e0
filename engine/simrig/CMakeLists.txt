# The simulator behind the device interfaces: the simulated Sawyer as an ArmBackend, the simulated SR300 as a
# CameraSource, a scene's obstacles for the planner, and the rig that wires them for a scan. Only the programs, the
# widgets and the tests use it; no engine module depends on it (tests/build/check_module_layering.py).
pomeseg_engine_module(simrig
  SOURCES contact_check.cpp first_snapshot.cpp planning_scene_builder.cpp simulated_camera.cpp simulated_rig.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::robot pomeseg::sim pomeseg::devices pomeseg::planning
  PRIVATE_DEPS pomeseg::io pomeseg::perception)
