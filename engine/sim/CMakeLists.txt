pomeseg_engine_module(sim
  SOURCES
    materials.cpp ray_caster.cpp realism.cpp scan_poses.cpp scene.cpp scene_spec.cpp session_simulation.cpp simulated_arm.cpp
    camera_simulation.cpp row_simulation.cpp sr300_simulator.cpp trellis_generator.cpp visibility.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::robot pomeseg::session
  PRIVATE_DEPS pomeseg::io nlohmann_json::nlohmann_json Threads::Threads)
