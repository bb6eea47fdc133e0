# The Annotate side: labelling the shown cloud (tools, classes, instances, review, undo), label files and projects.
pomeseg_widget_module(annotation
  SOURCES annotation_panel.cpp annotation_project.cpp annotation_review.cpp annotation_supervisor.cpp
          annotation_tools.cpp class_table_dialog.cpp
  PUBLIC_DEPS pomeseg::widgets_view pomeseg::core pomeseg::annotation Qt6::Widgets
  PRIVATE_DEPS pomeseg::io)
