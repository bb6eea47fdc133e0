# The Annotate side: the session (labels, settings, edits, review, files; no widget), the panel that mirrors it, the
# supervisor that wires it to the view, menus and recovery, and the class-table editor.
pomeseg_widget_module(annotation
  SOURCES annotation_panel.cpp annotation_recovery.cpp annotation_session.cpp annotation_session_files.cpp
          annotation_session_review.cpp annotation_session_tools.cpp annotation_supervisor.cpp class_table_dialog.cpp color_model_trainer.cpp view_review_panel.cpp
  PUBLIC_DEPS pomeseg::widgets_view pomeseg::core pomeseg::annotation pomeseg::io pomeseg::perception Qt6::Widgets Qt6::Concurrent)
