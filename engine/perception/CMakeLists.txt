pomeseg_engine_module(perception
  SOURCES
    back_projection.cpp color_filter.cpp depth_smoothing.cpp learned_color_model.cpp color_samples.cpp outlier_filter.cpp pipeline_config.cpp pixel_rays.cpp registration.cpp
    point_search.cpp run_output.cpp scan_pipeline.cpp supervoxels.cpp voxel_map.cpp
  PUBLIC_DEPS pomeseg::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS pomeseg::io nanoflann::nanoflann pcl_common pcl_kdtree pcl_search pcl_filters pcl_features pcl_registration pcl_segmentation pcl_octree
    opencv_core opencv_imgproc opencv_ml)
# PCL's ICP templates trip GCC 12's -O3 array-bounds analysis inside Eigen's SSE loads (false positives).
set_source_files_properties(registration.cpp scan_pipeline.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
