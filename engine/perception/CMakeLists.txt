pomeseg_engine_module(perception
  SOURCES back_projection.cpp voxel_map.cpp
  PUBLIC_DEPS pomeseg::core)
