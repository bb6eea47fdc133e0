pomeseg_engine_module(core
  SOURCES color_map.cpp point_cloud.cpp point_labels.cpp progress.cpp error.cpp intrinsics.cpp camera_profile.cpp pose.cpp random.cpp utc_time.cpp host_name.cpp memory_ceiling.cpp
          build_version.cpp "${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp"
  PUBLIC_DEPS Eigen3::Eigen)
target_compile_definitions(pomeseg_core PRIVATE POMESEG_PROJECT_VERSION="${PROJECT_VERSION}")

# The commit is re-read on every build (a target that always runs; the file changes only with the commit).
add_custom_target(pomeseg_build_commit
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp
          -P "${PROJECT_SOURCE_DIR}/cmake/WriteBuildInfo.cmake"
  BYPRODUCTS "${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp"
  COMMENT "" VERBATIM)
add_dependencies(pomeseg_core pomeseg_build_commit)
