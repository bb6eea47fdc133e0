# @brief Shipped data: scene presets for the simulator.
install(DIRECTORY scenes/ DESTINATION share/pomeseg/datasets/scenes COMPONENT datasets
        FILES_MATCHING PATTERN "*.json" PATTERN "*.md")
