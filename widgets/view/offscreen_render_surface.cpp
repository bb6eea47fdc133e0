#include "widgets/view/offscreen_render_surface.h"

#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cstring>

namespace pomeseg::widgets {

OffscreenRenderSurface::OffscreenRenderSurface() : window_(vtkSmartPointer<vtkRenderWindow>::New()) {
  window_->SetOffScreenRendering(1);
  window_->SetMultiSamples(0);  // llvmpipe: multisampling costs a lot and points do not need it
  window_->SetAlphaBitPlanes(0);
  window_->SetSize(size_.width(), size_.height());
  window_->SetWindowName("pomeseg offscreen view");
}

OffscreenRenderSurface::~OffscreenRenderSurface() {
  window_->Finalize();
}

vtkRenderWindow* OffscreenRenderSurface::window() const {
  return window_;
}

void OffscreenRenderSurface::setPixelSize(QSize size) {
  size_ = size.expandedTo(QSize(1, 1));
}

QImage OffscreenRenderSurface::render() {
  const int* current = window_->GetSize();
  if (current[0] != size_.width() || current[1] != size_.height()) {
    window_->SetSize(size_.width(), size_.height());
  }
  window_->Render();
  const int w = size_.width();
  const int h = size_.height();
  window_->GetRGBACharPixelData(0, 0, w - 1, h - 1, /*front=*/0, pixels_);
  QImage image(w, h, QImage::Format_RGBX8888);
  const auto* src = pixels_->GetPointer(0);
  const auto rowBytes = static_cast<std::size_t>(w) * 4;
  for (int row = 0; row < h; ++row) {  // VTK's first row is the bottom one
    std::memcpy(image.scanLine(h - 1 - row), src + static_cast<std::size_t>(row) * rowBytes, rowBytes);
  }
  return image;
}

OffscreenRenderSurface::DepthPatch OffscreenRenderSurface::readDepth(int x, int y, int radius) const {
  DepthPatch patch;
  patch.x0 = std::clamp(x - radius, 0, size_.width() - 1);
  patch.y0 = std::clamp(y - radius, 0, size_.height() - 1);
  const int x1 = std::clamp(x + radius, 0, size_.width() - 1);
  const int y1 = std::clamp(y + radius, 0, size_.height() - 1);
  patch.width = x1 - patch.x0 + 1;
  patch.height = y1 - patch.y0 + 1;
  patch.depth.resize(static_cast<std::size_t>(patch.width) * patch.height, 1.0F);
  window_->GetZbufferData(patch.x0, patch.y0, x1, y1, patch.depth.data());
  return patch;
}

}  // namespace pomeseg::widgets
