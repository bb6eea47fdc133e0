/// @brief OffscreenRenderSurface: a VTK render window rendered offscreen and read back as a QImage.
#pragma once

#include <QImage>
#include <QSize>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <vector>

class vtkRenderWindow;
class vtkFloatArray;
class vtkUnsignedCharArray;

namespace pomeseg::widgets {

/// Owns an offscreen vtkRenderWindow (GLX under X11/Xvfb; VTK 9.1 on Debian has no EGL/OSMesa)
/// and turns each rendered frame into a QImage. This is the Qt6 half of the view bridge: Debian's
/// VTK Qt module is Qt5-only, so the widget paints the image and forwards input to VTK.
///
/// Threading: GUI thread only, like every VTK rendering object in this project.
class OffscreenRenderSurface {
 public:
  OffscreenRenderSurface();
  ~OffscreenRenderSurface();
  OffscreenRenderSurface(const OffscreenRenderSurface&) = delete;
  OffscreenRenderSurface& operator=(const OffscreenRenderSurface&) = delete;

  [[nodiscard]] vtkRenderWindow* window() const;

  /// Size in physical (device) pixels; takes effect at the next render.
  void setPixelSize(QSize size);
  [[nodiscard]] QSize pixelSize() const { return size_; }

  /// Renders the window and returns the frame (opaque, top row first, physical pixels).
  [[nodiscard]] QImage render();

  /// Depth-buffer values (0 = near, 1 = far/background) of the last frame in a square of
  /// `radius` pixels around (x, y), VTK display coordinates (origin bottom-left). Row-major,
  /// bottom row first; the square is clipped to the window and its bounds are returned.
  struct DepthPatch {
    int x0 = 0;
    int y0 = 0;
    int width = 0;
    int height = 0;
    std::vector<float> depth;
  };
  [[nodiscard]] DepthPatch readDepth(int x, int y, int radius) const;

 private:
  vtkSmartPointer<vtkRenderWindow> window_;
  vtkNew<vtkUnsignedCharArray> pixels_;
  QSize size_{640, 480};
};

}  // namespace pomeseg::widgets
