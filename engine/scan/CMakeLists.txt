pomeseg_engine_module(scan
  SOURCES active_scan.cpp camera_defaults.cpp run_config.cpp scan_segmentation.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::devices pomeseg::perception pomeseg::planning pomeseg::segmentation nlohmann_json::nlohmann_json
  PRIVATE_DEPS pomeseg::io)
