pomeseg_engine_module(annotation
  SOURCES label_document.cpp label_export.cpp coco_rle.cpp view_masks.cpp training_export.cpp run_views.cpp label_transfer.cpp run_labels.cpp instance_spheres.cpp screen_selection.cpp region_fill.cpp review.cpp
          instance_split.cpp label_project.cpp
  PUBLIC_DEPS pomeseg::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS pomeseg::io pomeseg::perception pomeseg::session)
