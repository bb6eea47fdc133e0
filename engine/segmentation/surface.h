/// @brief Probabilistic fruit surfaces: the GP posterior-mean zero level set as a mesh with per-vertex std.
#pragma once

#include "engine/segmentation/gpis_model.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace pomeseg::segmentation {

struct SurfaceMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<float> stddev;  ///< posterior standard deviation of f at each vertex (≈ metres off the surface)
  std::vector<std::array<std::uint32_t, 3>> faces;
};

/// Conditions the fruit's GP (prior mean: `sphere`) on `observations` (targets 0) and finds, along
/// each vertex direction of an icosphere subdivided `subdivisions` times around the centre, where
/// the posterior mean crosses zero (bisection between 0.3 r and 2 r). Apples are star-shaped
/// about their centre, so this yields a closed, watertight mesh; directions without a crossing
/// keep the sphere's radius. The std is high where nothing was seen (the back of a fruit).
[[nodiscard]] SurfaceMesh reconstructSurface(const std::vector<Eigen::Vector3d>& observations, const Sphere& sphere,
                                             const GpisModel& model, int subdivisions = 3);

/// Binary little-endian PLY: vertex x y z std (CloudCompare shows std as a scalar field), faces.
/// Written atomically; throws core::InputError on failure.
void writeSurfacePly(const std::filesystem::path& path, const SurfaceMesh& mesh);

}  // namespace pomeseg::segmentation
