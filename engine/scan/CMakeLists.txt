pomeseg_engine_module(scan
  SOURCES active_scan.cpp simulated_rig.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::devices pomeseg::perception pomeseg::planning pomeseg::segmentation pomeseg::sim)
