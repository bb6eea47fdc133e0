pomeseg_engine_module(calibration
  SOURCES calibration_board.cpp board_detection.cpp hand_eye.cpp session_views.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::robot pomeseg::session
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_calib3d)
# ChArUco boards need OpenCV's contrib ArUco module (Debian: libopencv-contrib-dev, pulled in by libopencv-dev).
if(TARGET opencv_aruco)
  target_link_libraries(pomeseg_calibration PRIVATE opencv_aruco)
endif()
