#include "engine/perception/pixel_rays.h"

#include "engine/core/error.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

namespace pomeseg::perception {

PixelRays::PixelRays(const core::CameraIntrinsics& k) : intrinsics_(k) {
  if (const auto problem = k.problem()) {
    throw core::InputError("intrinsics", *problem);
  }
  std::string model = k.distortionModel;
  std::transform(model.begin(), model.end(), model.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::array<double, 5> c{};
  for (std::size_t i = 0; i < std::min<std::size_t>(5, k.distortionCoeffs.size()); ++i) {
    c[i] = k.distortionCoeffs[i];
    if (!std::isfinite(c[i])) {
      throw core::InputError("intrinsics distortion.coeffs", "must be finite numbers");
    }
  }
  const bool none =
      model.empty() || model == "none" || std::all_of(c.begin(), c.end(), [](double x) { return x == 0.0; });
  const bool opencv = model == "brown_conrady" || model == "plumb_bob" || model == "opencv";
  const bool inverse = model == "inverse_brown_conrady";
  if (!none && !opencv && !inverse) {
    throw core::InputError(
        "intrinsics distortion.model",
        "'" + k.distortionModel + "' is not supported (none, brown_conrady / plumb_bob, inverse_brown_conrady)");
  }
  if (!none && k.distortionCoeffs.size() < 4) {
    throw core::InputError("intrinsics distortion.coeffs", "needs at least 4 coefficients (k1 k2 p1 p2 [k3])");
  }
  rays_.resize(static_cast<std::size_t>(k.width) * k.height);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      double x = (u - k.cx) / k.fx;
      double y = (v - k.cy) / k.fy;
      if (inverse) {
        const double r2 = x * x + y * y;
        const double f = 1.0 + c[0] * r2 + c[1] * r2 * r2 + c[4] * r2 * r2 * r2;
        const double ux = x * f + 2.0 * c[2] * x * y + c[3] * (r2 + 2.0 * x * x);
        const double uy = y * f + 2.0 * c[3] * x * y + c[2] * (r2 + 2.0 * y * y);
        x = ux;
        y = uy;
      } else if (opencv && !none) {
        const double x0 = x;
        const double y0 = y;
        for (int it = 0; it < 20; ++it) {  // fixed-point undistortion, as cv::undistortPoints
          const double r2 = x * x + y * y;
          const double radial = 1.0 + c[0] * r2 + c[1] * r2 * r2 + c[4] * r2 * r2 * r2;
          const double dx = 2.0 * c[2] * x * y + c[3] * (r2 + 2.0 * x * x);
          const double dy = c[2] * (r2 + 2.0 * y * y) + 2.0 * c[3] * x * y;
          x = (x0 - dx) / radial;
          y = (y0 - dy) / radial;
        }
      }
      rays_[static_cast<std::size_t>(v) * k.width + u] = Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y));
    }
  }
}

}  // namespace pomeseg::perception
