pomeseg_add_test(app_cli_tests
  SOURCES cli/cli_info_test.cpp cli/cli_planning_test.cpp cli/cli_usage_test.cpp cli/cli_robot_test.cpp cli/cli_simulate_test.cpp cli/cli_perception_test.cpp cli/cli_segmentation_test.cpp cli/cli_experiment_test.cpp cli/cli_scene_file_test.cpp cli/cli_bench_quality_test.cpp cli/cli_color_stats_test.cpp cli/cli_color_model_test.cpp cli/cli_calibrate_test.cpp cli/cli_training_data_test.cpp cli/cli_cloudcompare_test.cpp cli/cli_label_transfer_test.cpp cli/cli_batch_test.cpp cli/cli_batch_slurm_test.cpp
  LIBS nlohmann_json::nlohmann_json pomeseg::session pomeseg::io pomeseg::annotation pomeseg::robot pomeseg::segmentation
  LABELS app)
add_dependencies(app_cli_tests pomeseg-cli pomeseg-armd)
if(POMESEG_BUILD_GUI)
  pomeseg_add_test(app_gui_tests GUI SOURCES gui/gui_screenshot_test.cpp gui/gui_demo_scan_test.cpp
    LIBS pomeseg::io pomeseg::gui_app LABELS app)
  add_dependencies(app_gui_tests pomeseg)
endif()
# pomeseg-armd soaked for a minute by eight clients (docs/reliability.md).
pomeseg_add_test(app_armd_soak_tests SOURCES armd/armd_soak_test.cpp LIBS pomeseg::devices pomeseg::robot
  LABELS "app;soak")
add_dependencies(app_armd_soak_tests pomeseg-armd)
# pomeseg-cli batch SIGKILLed 200 times at random moments (docs/reliability.md): minutes on 2 cores, its own limit.
pomeseg_add_test(app_batch_kill_tests SOURCES cli/cli_batch_kill_test.cpp LIBS nlohmann_json::nlohmann_json
  LABELS "app;kill" TIMEOUT 900)
add_dependencies(app_batch_kill_tests pomeseg-cli)
