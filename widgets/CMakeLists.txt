# @brief pomeseg_widgets: Qt6 widgets and the Qt6-VTK view bridge (VTK renders offscreen, Qt paints).
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)
add_library(pomeseg_widgets STATIC
  annotation_supervisor.cpp annotation_panel.cpp annotation_tools.cpp annotation_review.cpp annotation_project.cpp
  class_table_dialog.cpp color_mode.cpp main_window.cpp offscreen_render_surface.cpp scan_panels.cpp scan_session.cpp scan_supervisor.cpp scene_overlay.cpp pipeline_settings.cpp point_cloud_layer.cpp point_cloud_view.cpp
  scene_jobs.cpp view_defaults.cpp vtk_message_log.cpp
  ${PROJECT_SOURCE_DIR}/resources/pomeseg.qrc)
add_library(pomeseg::widgets ALIAS pomeseg_widgets)
target_include_directories(pomeseg_widgets PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(pomeseg_widgets
  PUBLIC pomeseg::core pomeseg::io pomeseg::devices pomeseg::segmentation pomeseg::annotation Qt6::Widgets Qt6::Concurrent
  PRIVATE pomeseg::sim pomeseg::simrig pomeseg::perception pomeseg::scan
          VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2
          VTK::InteractionStyle VTK::InteractionWidgets VTK::RenderingAnnotation VTK::RenderingFreeType)
pomeseg_target_defaults(pomeseg_widgets)
if(POMESEG_ROS_ENABLED)
  target_link_libraries(pomeseg_widgets PRIVATE pomeseg::rosbridge)
  target_compile_definitions(pomeseg_widgets PRIVATE POMESEG_HAVE_ROS=1)
endif()
target_compile_definitions(pomeseg_widgets PRIVATE POMESEG_SOURCE_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets")
# VTK's object factories (OpenGL2 render window, interactor styles, fonts) must be registered.
vtk_module_autoinit(TARGETS pomeseg_widgets
  MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType VTK::RenderingAnnotation)
