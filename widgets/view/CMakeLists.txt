# The 3D view and its Qt6-VTK bridge (VTK renders offscreen on the GUI thread, Qt paints the frame), its layers and
# overlays, colour modes and VTK's message capture. Every VTK object of the program lives here.
pomeseg_widget_module(view
  SOURCES color_mode.cpp nearest_per_pixel.cpp offscreen_render_surface.cpp point_cloud_layer.cpp point_cloud_view.cpp scene_overlay.cpp
          palette_table.cpp scalar_bar_layer.cpp view_defaults.cpp vtk_message_log.cpp wheel_guard.cpp ${PROJECT_SOURCE_DIR}/resources/pomeseg.qrc
  PUBLIC_DEPS pomeseg::core pomeseg::annotation Qt6::Widgets
  PRIVATE_DEPS VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2 VTK::InteractionStyle
               VTK::InteractionWidgets VTK::RenderingAnnotation VTK::RenderingFreeType)
# VTK's object factories (OpenGL2 render window, interactor styles, fonts) must be registered.
vtk_module_autoinit(TARGETS pomeseg_widgets_view
  MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType VTK::RenderingAnnotation)
