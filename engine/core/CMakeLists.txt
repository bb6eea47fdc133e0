pomeseg_engine_module(core
  SOURCES point_cloud.cpp progress.cpp error.cpp
  PUBLIC_DEPS Eigen3::Eigen)
