# The main window: menus, docks, file loading on a worker thread, settings; it puts the view, the scan and the
# annotation sides together. pomeseg::widgets is what the program and the GUI tests link.
pomeseg_widget_module(window
  SOURCES batch_panel.cpp cloud_figures.cpp key_bindings.cpp label_file_dialog.cpp main_window.cpp main_window_layouts.cpp main_window_batch.cpp main_window_training_data.cpp scene_jobs.cpp
  PUBLIC_DEPS pomeseg::widgets_view pomeseg::widgets_scan pomeseg::widgets_annotation pomeseg::core pomeseg::io
              pomeseg::batch Qt6::Widgets Qt6::Concurrent
  PRIVATE_DEPS pomeseg::annotation pomeseg::perception pomeseg::sim pomeseg::simrig)
target_compile_definitions(pomeseg_widgets_window PRIVATE POMESEG_SOURCE_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets")
add_library(pomeseg::widgets ALIAS pomeseg_widgets_window)
