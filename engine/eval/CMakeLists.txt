pomeseg_engine_module(eval
  SOURCES detection_metrics.cpp part_metrics.cpp label_metrics.cpp label_report.cpp plot.cpp summary_statistics.cpp color_statistics.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::perception
  PRIVATE_DEPS pomeseg::io nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
