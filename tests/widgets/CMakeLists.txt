pomeseg_add_test(widgets_tests GUI
  SOURCES point_cloud_view_test.cpp point_cloud_view_interaction_test.cpp main_window_test.cpp scan_supervisor_test.cpp annotation_test.cpp annotation_review_test.cpp view_defaults_test.cpp
          view_test_helpers.cpp
  LIBS pomeseg::io)
# The same view tests at a device pixel ratio of 2 (HiDPI).
add_test(NAME widgets_hidpi_tests COMMAND widgets_tests --gtest_filter=PointCloudViewTest.*:PointCloudViewInteraction.*)
set_tests_properties(widgets_hidpi_tests PROPERTIES
  LABELS gui ENVIRONMENT "${POMESEG_TEST_ENVIRONMENT};QT_SCALE_FACTOR=2;POMESEG_EXPECT_DPR=2" TIMEOUT 300)
