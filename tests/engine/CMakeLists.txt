pomeseg_add_test(engine_core_tests
  SOURCES core/point_cloud_test.cpp core/progress_test.cpp core/error_test.cpp
  LIBS pomeseg::core LABELS engine)
pomeseg_add_test(engine_io_tests
  SOURCES io/pcd_reader_test.cpp io/ply_reader_test.cpp io/cloud_writer_test.cpp io/header_limits_test.cpp
  LIBS pomeseg::io LABELS engine)
