# @brief Installed desktop integration files. The Qt resource bundle (pomeseg.qrc) is compiled
# into the view's library (widgets/view/CMakeLists.txt).
install(FILES pomeseg.desktop DESTINATION share/applications COMPONENT applications)
install(FILES icons/pomeseg.svg DESTINATION share/icons/hicolor/scalable/apps COMPONENT applications)
install(FILES config/default.json DESTINATION share/pomeseg/config COMPONENT applications)
