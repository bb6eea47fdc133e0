# The Scan side: the session that runs an active scan on a worker thread, its panels and docks, the supervisor that
# wires them to the view, and the pipeline-settings editor.
pomeseg_widget_module(scan
  SOURCES camera_panel.cpp frame_images.cpp palette_gradient.cpp pipeline_settings.cpp scan_outcome.cpp
          scan_overlays.cpp scan_panels.cpp scan_session.cpp scan_settings.cpp scan_supervisor.cpp
  PUBLIC_DEPS pomeseg::widgets_view pomeseg::core pomeseg::devices pomeseg::planning pomeseg::segmentation
              pomeseg::scan Qt6::Widgets
  PRIVATE_DEPS pomeseg::annotation pomeseg::io pomeseg::perception pomeseg::robot pomeseg::sim pomeseg::simrig)
if(POMESEG_ROS_ENABLED)
  target_link_libraries(pomeseg_widgets_scan PRIVATE pomeseg::rosbridge)
  target_compile_definitions(pomeseg_widgets_scan PRIVATE POMESEG_HAVE_ROS=1)
endif()
