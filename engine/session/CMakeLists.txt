pomeseg_engine_module(session
  SOURCES session.cpp session_reader.cpp session_writer.cpp
  PUBLIC_DEPS pomeseg::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS pomeseg::io)
