# @brief GUI tests of the widget modules (label "gui": real windows under xvfb-run -a), one program per module.
pomeseg_add_test(widgets_view_tests GUI
  SOURCES view/point_cloud_view_test.cpp view/point_cloud_view_interaction_test.cpp view/view_defaults_test.cpp
          view/nearest_per_pixel_test.cpp
          view/view_test_helpers.cpp
  LIBS pomeseg::widgets_view pomeseg::io)
# The same view tests at a device pixel ratio of 2 (HiDPI).
add_test(NAME widgets_hidpi_tests COMMAND widgets_view_tests --gtest_filter=PointCloudViewTest.*:PointCloudViewInteraction.*)
set_tests_properties(widgets_hidpi_tests PROPERTIES
  LABELS gui ENVIRONMENT "${POMESEG_TEST_ENVIRONMENT};QT_SCALE_FACTOR=2;POMESEG_EXPECT_DPR=2" TIMEOUT 300)
pomeseg_add_test(widgets_scan_tests GUI SOURCES scan/scan_supervisor_test.cpp LIBS pomeseg::widgets_scan pomeseg::io)
pomeseg_add_test(widgets_annotation_tests GUI
  SOURCES annotation/annotation_test.cpp annotation/annotation_review_test.cpp annotation/color_model_training_test.cpp
  LIBS pomeseg::widgets_annotation pomeseg::io)
pomeseg_add_test(widgets_window_tests GUI SOURCES window/main_window_test.cpp ../support/modal_dialog_watchdog_test.cpp
  LIBS pomeseg::widgets pomeseg::io)
# The widget modules' pure parts (no display needed).
pomeseg_add_test(widgets_scan_logic_tests SOURCES scan/scan_outcome_test.cpp
  LIBS pomeseg::widgets_scan nlohmann_json::nlohmann_json LABELS widgets)
pomeseg_add_test(widgets_annotation_logic_tests SOURCES annotation/annotation_session_test.cpp
  LIBS pomeseg::widgets_annotation pomeseg::io LABELS widgets)
