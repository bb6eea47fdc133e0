// GP surface reconstruction: a closed mesh at the skin, uncertain where nothing was seen, and its PLY file.
#include "engine/segmentation/surface.h"

#include "engine/core/error.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace pomeseg::segmentation {
namespace {

/// Points on the +z cap of `s` (polar angle ≤ 70°), with a 3 mm bump around the pole.
std::vector<Eigen::Vector3d> capPoints(const Sphere& s, double bump) {
  std::vector<Eigen::Vector3d> out;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 120; ++i) {
    const double cosTheta = 1.0 - u(rng) * (1.0 - std::cos(70.0 * M_PI / 180.0));
    const double phi = 2.0 * M_PI * u(rng);
    const double sinTheta = std::sqrt(1.0 - cosTheta * cosTheta);
    const Eigen::Vector3d d(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
    const double r = s.radius + bump * std::exp(-(1.0 - cosTheta) * 40.0);
    out.push_back(s.centre + r * d);
  }
  return out;
}

TEST(Surface, ZeroLevelSetLiesOnTheObservedSkinAndIsClosed) {
  const GpisModel model;
  const Sphere s{Eigen::Vector3d(0.2, 0.1, 0.5), 0.04};
  const SurfaceMesh mesh = reconstructSurface(capPoints(s, 0.0), s, model, 3);
  ASSERT_EQ(mesh.vertices.size(), 642U);  // icosphere, 3 subdivisions
  ASSERT_EQ(mesh.stddev.size(), mesh.vertices.size());
  ASSERT_EQ(mesh.faces.size(), 1280U);
  for (const auto& v : mesh.vertices) {
    EXPECT_NEAR((v.cast<double>() - s.centre).norm(), s.radius, 0.002);
  }
  // Watertight: every edge is shared by exactly two faces.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const auto a = f[static_cast<std::size_t>(k)];
      const auto b = f[static_cast<std::size_t>((k + 1) % 3)];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (const auto& [edge, count] : edges) {
    ASSERT_EQ(count, 2);
  }
}

TEST(Surface, FollowsShapeTheSphereDoesNotHaveAndIsUncertainBehind) {
  const GpisModel model;
  const Sphere s{Eigen::Vector3d(0, 0, 0.5), 0.04};
  const SurfaceMesh mesh = reconstructSurface(capPoints(s, 0.003), s, model, 3);
  double poleRadius = 0.0;
  double frontStd = 0.0;
  double backStd = 0.0;
  int front = 0;
  int back = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d d = mesh.vertices[i].cast<double>() - s.centre;
    const double cosTheta = d.normalized().z();
    if (cosTheta > 0.999) {
      poleRadius = d.norm();
    }
    if (cosTheta > 0.6) {
      frontStd += mesh.stddev[i];
      ++front;
    } else if (cosTheta < -0.6) {
      backStd += mesh.stddev[i];
      ++back;
    }
  }
  EXPECT_GT(poleRadius, s.radius + 0.0015);  // the bump is reconstructed (at least half of it)
  ASSERT_GT(front, 0);
  ASSERT_GT(back, 0);
  EXPECT_GT(backStd / back, 2.0 * frontStd / front);
  EXPECT_NEAR(backStd / back, model.signalSigma, 0.2 * model.signalSigma);  // the prior std where unseen
}

TEST(Surface, NoObservationsGiveThePriorSphere) {
  const GpisModel model;
  const Sphere s{Eigen::Vector3d(0, 0, 0.5), 0.042};
  const SurfaceMesh mesh = reconstructSurface({}, s, model, 1);
  ASSERT_EQ(mesh.vertices.size(), 42U);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    EXPECT_NEAR((mesh.vertices[i].cast<double>() - s.centre).norm(), s.radius, 1e-5);
    EXPECT_NEAR(mesh.stddev[i], model.signalSigma, 1e-6);
  }
}

TEST(Surface, PlyFileHasTheMeshAndFailsClearly) {
  const GpisModel model;
  const Sphere s{Eigen::Vector3d(0, 0, 0.5), 0.04};
  const SurfaceMesh mesh = reconstructSurface(capPoints(s, 0.0), s, model, 2);
  const test::TempDir dir;
  writeSurfacePly(dir / "0.ply", mesh);
  const std::string bytes = test::readFile(dir / "0.ply");
  const auto headerEnd = bytes.find("end_header\n");
  ASSERT_NE(headerEnd, std::string::npos);
  const std::string header = bytes.substr(0, headerEnd);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("element vertex " + std::to_string(mesh.vertices.size())), std::string::npos);
  EXPECT_NE(header.find("property float scalar_std"), std::string::npos);
  EXPECT_NE(header.find("element face " + std::to_string(mesh.faces.size())), std::string::npos);
  // 4 floats per vertex, 1 count byte + 3 uint32 per face.
  EXPECT_EQ(bytes.size() - headerEnd - 11, mesh.vertices.size() * 16 + mesh.faces.size() * 13);
  EXPECT_THROW(writeSurfacePly(dir / "missing" / "folder" / "0.ply", mesh), core::InputError);
}

}  // namespace
}  // namespace pomeseg::segmentation
