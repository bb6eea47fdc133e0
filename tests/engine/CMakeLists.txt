pomeseg_add_test(engine_core_tests
  SOURCES core/point_cloud_test.cpp core/memory_ceiling_test.cpp core/camera_profile_test.cpp core/progress_test.cpp core/error_test.cpp ../support/eigen_matchers_test.cpp
  LIBS pomeseg::core LABELS engine)
pomeseg_add_test(engine_io_tests
  SOURCES io/pcd_reader_test.cpp io/ply_reader_test.cpp io/cloud_writer_test.cpp io/header_limits_test.cpp io/json_file_test.cpp io/label_files_test.cpp io/box_annotations_test.cpp io/voc_coco_boxes_test.cpp
  LIBS pomeseg::io LABELS engine)
pomeseg_add_test(engine_robot_tests SOURCES robot/kinematics_test.cpp robot/mount_file_test.cpp LIBS pomeseg::robot LABELS engine)
pomeseg_add_test(engine_calibration_tests
  SOURCES calibration/hand_eye_test.cpp calibration/calibration_board_test.cpp
  LIBS pomeseg::calibration pomeseg::sim opencv_core opencv_imgproc LABELS engine)
if(TARGET opencv_aruco)
  target_link_libraries(engine_calibration_tests PRIVATE opencv_aruco)
endif()
pomeseg_add_test(engine_sim_tests
  SOURCES sim/scene_spec_test.cpp sim/trellis_generator_test.cpp sim/ray_caster_test.cpp sim/sr300_noise_test.cpp
          sim/ground_truth_test.cpp sim/simulated_arm_test.cpp sim/visibility_test.cpp sim/illumination_test.cpp
          sim/camera_simulation_test.cpp
  LIBS pomeseg::sim pomeseg::perception LABELS engine)
pomeseg_add_test(engine_session_tests SOURCES session/session_test.cpp session/session_errors_test.cpp
  LIBS pomeseg::session pomeseg::sim pomeseg::simrig pomeseg::devices pomeseg::io LABELS engine)
pomeseg_add_test(engine_perception_tests
  SOURCES perception/back_projection_test.cpp perception/back_projection_real_test.cpp perception/voxel_map_test.cpp
          perception/filters_test.cpp perception/depth_smoothing_test.cpp perception/learned_color_model_test.cpp perception/registration_test.cpp perception/supervoxels_test.cpp
          perception/scan_pipeline_test.cpp perception/point_search_test.cpp
  LIBS pomeseg::perception pomeseg::sim pomeseg::simrig pomeseg::io pcl_common pcl_filters LABELS engine)
pomeseg_add_test(engine_segmentation_tests
  SOURCES segmentation/incremental_cholesky_test.cpp segmentation/gpis_likelihood_test.cpp segmentation/sampler_test.cpp
          segmentation/posterior_test.cpp segmentation/segmentation_test.cpp segmentation/surface_test.cpp
          segmentation/shape_posterior_test.cpp segmentation/shape_geweke_test.cpp segmentation/free_space_test.cpp segmentation/streaming_test.cpp segmentation/segmentation_reader_test.cpp
  LIBS pomeseg::segmentation pomeseg::eval pomeseg::io nlohmann_json::nlohmann_json LABELS engine)
pomeseg_add_test(engine_eval_tests SOURCES eval/detection_metrics_test.cpp eval/label_metrics_test.cpp eval/summary_statistics_test.cpp eval/color_statistics_test.cpp
  LIBS pomeseg::eval LABELS engine)
pomeseg_add_test(engine_planning_tests
  SOURCES planning/collision_test.cpp planning/workcell_test.cpp planning/planners_test.cpp planning/time_parameterization_test.cpp planning/viewpoint_test.cpp
  LIBS pomeseg::planning pomeseg::sim pomeseg::simrig pomeseg::io pomeseg::perception LABELS engine)
target_compile_definitions(engine_planning_tests PRIVATE POMESEG_SOURCE_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets")
pomeseg_add_test(engine_devices_tests
  SOURCES devices/armd_protocol_test.cpp devices/armd_server_test.cpp
  LIBS pomeseg::devices pomeseg::planning pomeseg::sim pomeseg::simrig LABELS engine)
pomeseg_add_test(engine_scan_tests SOURCES scan/active_scan_preview_test.cpp scan/camera_defaults_test.cpp scan/scan_segmentation_test.cpp LIBS pomeseg::scan pomeseg::simrig pomeseg::io LABELS engine)
target_compile_definitions(engine_scan_tests PRIVATE POMESEG_SOURCE_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets")
pomeseg_add_test(engine_annotation_tests SOURCES annotation/annotation_test.cpp annotation/annotation_tools_test.cpp annotation/label_export_test.cpp annotation/coco_rle_test.cpp
  LIBS pomeseg::annotation pomeseg::io nlohmann_json::nlohmann_json LABELS engine)
pomeseg_add_test(engine_simrig_tests SOURCES simrig/first_snapshot_test.cpp simrig/contact_check_test.cpp LIBS pomeseg::simrig LABELS engine)
pomeseg_add_test(engine_batch_tests SOURCES batch/manifest_test.cpp batch/batch_folder_test.cpp
  LIBS pomeseg::batch pomeseg::io nlohmann_json::nlohmann_json LABELS engine)

# The kill harness (tests/engine/reliability): crash_writer saves one kind of user file over and over until it is
# killed; the test kills it 200 times per kind and reads what is left.
add_library(pomeseg_versioned_writes STATIC reliability/versioned_writes.cpp)
target_link_libraries(pomeseg_versioned_writes PUBLIC pomeseg::annotation pomeseg::batch pomeseg::io
                                                      nlohmann_json::nlohmann_json)
target_include_directories(pomeseg_versioned_writes PUBLIC "${PROJECT_SOURCE_DIR}")
pomeseg_target_defaults(pomeseg_versioned_writes)
add_executable(crash_writer reliability/crash_writer_main.cpp)
target_link_libraries(crash_writer PRIVATE pomeseg_versioned_writes)
pomeseg_target_defaults(crash_writer)
pomeseg_add_test(engine_crash_safety_tests SOURCES reliability/crash_safety_test.cpp
  LIBS pomeseg_versioned_writes LABELS engine)
target_compile_definitions(engine_crash_safety_tests PRIVATE CRASH_WRITER_PATH="$<TARGET_FILE:crash_writer>")
add_dependencies(engine_crash_safety_tests crash_writer)
