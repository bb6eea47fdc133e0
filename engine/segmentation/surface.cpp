#include "engine/segmentation/surface.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

#include <Eigen/Cholesky>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

namespace pomeseg::segmentation {
namespace {

void icosphere(int subdivisions, std::vector<Eigen::Vector3d>& v, std::vector<std::array<std::uint32_t, 3>>& f) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
       {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) {
    p.normalize();
  }
  f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
       {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
       {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) {
        return it->second;
      }
      v.push_back((v[a] + v[b]).normalized());
      const auto index = static_cast<std::uint32_t>(v.size() - 1);
      mid[key] = index;
      return index;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (const auto& tri : f) {
      const std::uint32_t a = midpoint(tri[0], tri[1]);
      const std::uint32_t b = midpoint(tri[1], tri[2]);
      const std::uint32_t c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f.swap(next);
  }
}

}  // namespace

SurfaceMesh reconstructSurface(const std::vector<Eigen::Vector3d>& observations, const Sphere& sphere,
                               const GpisModel& model, int subdivisions) {
  std::vector<Eigen::Vector3d> directions;
  std::vector<std::array<std::uint32_t, 3>> faces;
  icosphere(subdivisions, directions, faces);
  const auto n = static_cast<Eigen::Index>(observations.size());
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::VectorXd weights;
  if (n > 0) {
    llt.compute(model.covarianceWithNoise(observations));
    Eigen::VectorXd r(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      r[i] = -sphere.signedDistance(observations[static_cast<std::size_t>(i)]);
    }
    weights = llt.solve(r);
  }
  const auto kvec = [&](const Eigen::Vector3d& x) {
    Eigen::VectorXd k(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      k[i] = model.kernel(x, observations[static_cast<std::size_t>(i)]);
    }
    return k;
  };
  const auto mean = [&](const Eigen::Vector3d& x) {
    return sphere.signedDistance(x) + (n > 0 ? kvec(x).dot(weights) : 0.0);
  };
  SurfaceMesh mesh;
  mesh.faces = faces;
  for (const auto& d : directions) {
    double lo = 0.3 * sphere.radius;
    double hi = 2.0 * sphere.radius;
    double rho = sphere.radius;
    if (mean(sphere.centre + lo * d) < 0.0 && mean(sphere.centre + hi * d) > 0.0) {
      for (int it = 0; it < 30; ++it) {
        const double m = 0.5 * (lo + hi);
        (mean(sphere.centre + m * d) < 0.0 ? lo : hi) = m;
      }
      rho = 0.5 * (lo + hi);
    }
    const Eigen::Vector3d x = sphere.centre + rho * d;
    double variance = model.signalSigma * model.signalSigma;
    if (n > 0) {
      const Eigen::VectorXd k = kvec(x);
      variance -= k.dot(llt.solve(k));
    }
    mesh.vertices.push_back(x.cast<float>());
    mesh.stddev.push_back(static_cast<float>(std::sqrt(std::max(0.0, variance))));
  }
  return mesh;
}

void writeSurfacePly(const std::filesystem::path& path, const SurfaceMesh& mesh) {
  io::replaceFileAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment pomeseg GPIS surface: posterior mean zero level set, base "
           "frame, metres\n"
        << "element vertex " << mesh.vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nproperty float scalar_std\n"
        << "element face " << mesh.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      out.write(reinterpret_cast<const char*>(mesh.vertices[i].data()),
                12);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
      out.write(reinterpret_cast<const char*>(&mesh.stddev[i]),
                4);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
    }
    for (const auto& f : mesh.faces) {
      const unsigned char three = 3;
      out.write(reinterpret_cast<const char*>(&three), 1);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
      for (const std::uint32_t v : f) {
        const auto i = static_cast<std::int32_t>(v);
        out.write(reinterpret_cast<const char*>(&i), 4);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
      }
    }
    out.close();
    if (!out) {
      throw core::InputError(path.string(), "cannot write (disk full?)");
    }
  });
}

}  // namespace pomeseg::segmentation
