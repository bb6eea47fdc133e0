pomeseg_engine_module(io
  SOURCES
    ascii_body_check.cpp atomic_file.cpp cloud_file_info.cpp folder_confinement.cpp cloud_reader.cpp cloud_writer.cpp header_text.cpp data_paths.cpp image_io.cpp
    annotated_images.cpp box_annotations.cpp json_file.cpp label_files.cpp voc_coco_boxes.cpp
    pcd_header.cpp pcl_cloud_conversion.cpp pcl_silence.cpp ply_header.cpp
  PUBLIC_DEPS pomeseg::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS pcl_common pcl_io opencv_core opencv_imgproc opencv_imgcodecs tinyxml2)
