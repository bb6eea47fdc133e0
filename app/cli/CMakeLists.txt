add_executable(pomeseg-cli main.cpp batch_command.cpp bag_command.cpp bag_session.cpp bench_command.cpp calibrate_command.cpp bench_gibbs_command.cpp bench_planners_command.cpp bench_views_command.cpp bench_quality_command.cpp quality_run.cpp view_experiment.cpp experiment_command.cpp cli_output.cpp color_stats_command.cpp color_model_command.cpp evaluate_command.cpp export_command.cpp transfer_labels_command.cpp label_sources.cpp info_command.cpp import_command.cpp robot_command.cpp scan_command.cpp simulate_command.cpp)
target_link_libraries(pomeseg-cli PRIVATE pomeseg::io pomeseg::robot pomeseg::calibration pomeseg::sim pomeseg::perception pomeseg::devices pomeseg::segmentation pomeseg::eval pomeseg::annotation pomeseg::planning pomeseg::scan pomeseg::batch pomeseg::simrig CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(pomeseg-cli PRIVATE POMESEG_VERSION="${PROJECT_VERSION}"
  POMESEG_SOURCE_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets"
  POMESEG_SOURCE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
pomeseg_target_defaults(pomeseg-cli)
if(POMESEG_ROS_ENABLED)
  target_link_libraries(pomeseg-cli PRIVATE pomeseg::rosbridge)
  target_compile_definitions(pomeseg-cli PRIVATE POMESEG_HAVE_ROS=1)
endif()
install(TARGETS pomeseg-cli RUNTIME DESTINATION bin COMPONENT applications)
