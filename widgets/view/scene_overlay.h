/// @brief SceneOverlay: what the 3D view draws over the cloud — camera frustums, candidates, the arm, a trajectory,
/// apple surfaces and labels — and its VTK layer (all but the labels).
#pragma once

#include "engine/core/point_cloud.h"

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>
#include <vector>

class vtkRenderer;

namespace pomeseg::widgets {

/// Plain geometry in `base` (value type; built on any thread).
struct SceneOverlay {
  struct Line {
    Eigen::Vector3f a = Eigen::Vector3f::Zero();
    Eigen::Vector3f b = Eigen::Vector3f::Zero();
    core::Rgb8 color;
  };
  struct Marker {
    Eigen::Vector3f position = Eigen::Vector3f::Zero();
    core::Rgb8 color;
  };
  struct Label {
    Eigen::Vector3f position = Eigen::Vector3f::Zero();  ///< where the text's bottom centre sits
    std::string text;
    core::Rgb8 color;
  };
  struct Mesh {
    std::vector<Eigen::Vector3f> vertices;
    std::vector<core::Rgb8> colors;  ///< per vertex
    std::vector<std::array<std::uint32_t, 3>> faces;
  };
  std::vector<Line> lines;       ///< thin: frustums, trajectory
  std::vector<Line> thickLines;  ///< the arm's links
  std::vector<Marker> markers;   ///< candidate viewpoints
  std::vector<Mesh> meshes;      ///< apple surfaces (translucent, hideable)
  std::vector<Mesh> solids;      ///< opaque volumes: the arm's links (its collision capsules and spheres)
  std::vector<Label> labels;     ///< apple ids beside the apples (PointCloudView paints them over the frame)
  /// The box of every line, marker, mesh and solid (labels are text: not included).
  [[nodiscard]] core::Bounds bounds() const;
  [[nodiscard]] bool empty() const {
    return lines.empty() && thickLines.empty() && markers.empty() && meshes.empty() && solids.empty() && labels.empty();
  }
};

/// Adds the four edges and the apex lines of a camera's viewing pyramid (`depth` m deep, SR300 field of view).
void addFrustum(SceneOverlay& overlay, const Eigen::Isometry3d& camera, core::Rgb8 color, double depth = 0.12);

/// Appends a capsule from `a` to `b` of `radius` (a sphere when a == b) to `mesh`, `segments` around its axis.
void addCapsule(SceneOverlay::Mesh& mesh, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius,
                core::Rgb8 color, int segments = 12);

/// Owns the VTK actors of an overlay. Threading: GUI thread only (VTK objects).
class OverlayLayer {
 public:
  explicit OverlayLayer(vtkRenderer* renderer);
  ~OverlayLayer();
  OverlayLayer(const OverlayLayer&) = delete;
  OverlayLayer& operator=(const OverlayLayer&) = delete;
  void set(const SceneOverlay& overlay);
  [[nodiscard]] const SceneOverlay& current() const { return current_; }
  /// Draws or hides the meshes (the apple surfaces: they can hide the points and their entropy colours).
  void setMeshesVisible(bool visible);
  [[nodiscard]] bool meshesVisible() const { return meshesVisible_; }

 private:
  struct Actors;
  std::unique_ptr<Actors> actors_;
  SceneOverlay current_;
  bool meshesVisible_ = true;
};

}  // namespace pomeseg::widgets
