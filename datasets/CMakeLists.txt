# @brief Shipped data: the sample cloud the GUI opens by default (later: scene presets).
install(DIRECTORY samples/ DESTINATION share/pomeseg/datasets/samples COMPONENT datasets
        FILES_MATCHING PATTERN "*.pcd" PATTERN "*.json" PATTERN "*.py")
