pomeseg_engine_module(core
  SOURCES color_map.cpp point_cloud.cpp point_labels.cpp progress.cpp error.cpp intrinsics.cpp camera_profile.cpp pose.cpp random.cpp utc_time.cpp
  PUBLIC_DEPS Eigen3::Eigen)
