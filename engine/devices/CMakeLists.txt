pomeseg_engine_module(devices
  SOURCES armd_client.cpp armd_protocol.cpp armd_server.cpp motion_service.cpp session_camera.cpp tcp_socket.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::session pomeseg::robot pomeseg::planning nlohmann_json::nlohmann_json Threads::Threads)
