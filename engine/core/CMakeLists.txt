pomeseg_engine_module(core
  SOURCES point_cloud.cpp point_labels.cpp progress.cpp error.cpp intrinsics.cpp pose.cpp random.cpp
  PUBLIC_DEPS Eigen3::Eigen)
