#include "widgets/view/scene_overlay.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <numbers>

namespace pomeseg::widgets {
namespace {

struct Part {
  vtkSmartPointer<vtkPolyData> data = vtkSmartPointer<vtkPolyData>::New();
  vtkSmartPointer<vtkPolyDataMapper> mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  vtkSmartPointer<vtkActor> actor = vtkSmartPointer<vtkActor>::New();
  Part() {
    mapper->SetInputData(data);
    mapper->SetScalarModeToUsePointData();
    mapper->SetColorModeToDirectScalars();
    actor->SetMapper(mapper);
    actor->PickableOff();
  }
};

vtkSmartPointer<vtkUnsignedCharArray> colorArray() {
  auto colors = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colors->SetNumberOfComponents(3);
  colors->SetName("colors");
  return colors;
}

void setLines(Part& part, const std::vector<SceneOverlay::Line>& lines) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  auto colors = colorArray();
  for (const auto& l : lines) {
    const vtkIdType a = points->InsertNextPoint(l.a.x(), l.a.y(), l.a.z());
    const vtkIdType b = points->InsertNextPoint(l.b.x(), l.b.y(), l.b.z());
    const vtkIdType ids[2] = {a, b};
    cells->InsertNextCell(2, ids);
    for (int k = 0; k < 2; ++k) {
      colors->InsertNextTuple3(l.color.r, l.color.g, l.color.b);
    }
  }
  part.data->Initialize();
  part.data->SetPoints(points);
  part.data->SetLines(cells);
  part.data->GetPointData()->SetScalars(colors);
  part.data->Modified();
  part.actor->SetVisibility(!lines.empty());
}

void setMeshes(Part& part, const std::vector<SceneOverlay::Mesh>& meshes, bool visible) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  auto colors = colorArray();
  for (const auto& mesh : meshes) {
    const vtkIdType offset = points->GetNumberOfPoints();
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      points->InsertNextPoint(mesh.vertices[i].x(), mesh.vertices[i].y(), mesh.vertices[i].z());
      const core::Rgb8 c = i < mesh.colors.size() ? mesh.colors[i] : core::Rgb8{200, 200, 200};
      colors->InsertNextTuple3(c.r, c.g, c.b);
    }
    for (const auto& f : mesh.faces) {
      const vtkIdType ids[3] = {offset + f[0], offset + f[1], offset + f[2]};
      cells->InsertNextCell(3, ids);
    }
  }
  part.data->Initialize();
  part.data->SetPoints(points);
  part.data->SetPolys(cells);
  part.data->GetPointData()->SetScalars(colors);
  part.data->Modified();
  part.actor->SetVisibility(visible && !meshes.empty());
}

}  // namespace

core::Bounds SceneOverlay::bounds() const {
  core::Bounds box;
  for (const auto* set : {&lines, &thickLines}) {
    for (const auto& l : *set) {
      box.extend(l.a);
      box.extend(l.b);
    }
  }
  for (const auto& m : markers) {
    box.extend(m.position);
  }
  for (const auto* set : {&meshes, &solids}) {
    for (const auto& mesh : *set) {
      for (const auto& v : mesh.vertices) {
        box.extend(v);
      }
    }
  }
  return box;
}

void addCapsule(SceneOverlay::Mesh& mesh, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius,
                core::Rgb8 color, int segments) {
  // Rings from the pole beyond `a` to the pole beyond `b`: a half sphere at each end, joined by the cylinder between
  // the two equators.
  const Eigen::Vector3f along =
      (b - a).norm() > 1e-6F ? Eigen::Vector3f((b - a).normalized()) : Eigen::Vector3f::UnitZ();
  const Eigen::Vector3f u = along.unitOrthogonal();
  const Eigen::Vector3f v = along.cross(u);
  constexpr int kLatitudes = 4;  // rings per half sphere, the equator included
  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  std::vector<std::pair<Eigen::Vector3f, float>> rings;  // centre, radius
  for (int k = 0; k <= kLatitudes; ++k) {
    const float phi = -std::numbers::pi_v<float> / 2.0F * (1.0F - static_cast<float>(k) / kLatitudes);
    rings.emplace_back(a + along * (radius * std::sin(phi)), radius * std::cos(phi));
  }
  for (int k = 0; k <= kLatitudes; ++k) {
    const float phi = std::numbers::pi_v<float> / 2.0F * static_cast<float>(k) / kLatitudes;
    rings.emplace_back(b + along * (radius * std::sin(phi)), radius * std::cos(phi));
  }
  for (const auto& [centre, rho] : rings) {
    for (int j = 0; j < segments; ++j) {
      const float theta = 2.0F * std::numbers::pi_v<float> * static_cast<float>(j) / segments;
      mesh.vertices.push_back(centre + rho * (std::cos(theta) * u + std::sin(theta) * v));
      mesh.colors.push_back(color);
    }
  }
  const auto n = static_cast<std::uint32_t>(segments);
  for (std::uint32_t r = 0; r + 1 < rings.size(); ++r) {
    for (std::uint32_t j = 0; j < n; ++j) {
      const std::uint32_t p = first + r * n + j;
      const std::uint32_t q = first + r * n + (j + 1) % n;
      mesh.faces.push_back({p, q, p + n});
      mesh.faces.push_back({q, q + n, p + n});
    }
  }
}

void addFrustum(SceneOverlay& overlay, const Eigen::Isometry3d& camera, core::Rgb8 color, double depth) {
  // SR300 depth: about 68° × 54° (fx 475 px over 640 × 480).
  const double hx = depth * 320.0 / 475.0;
  const double hy = depth * 240.0 / 475.0;
  const Eigen::Vector3f apex = camera.translation().cast<float>();
  std::array<Eigen::Vector3f, 4> corners;
  const std::array<std::pair<double, double>, 4> signs{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
  for (std::size_t i = 0; i < 4; ++i) {
    corners[i] = (camera * Eigen::Vector3d(signs[i].first * hx, signs[i].second * hy, depth)).cast<float>();
  }
  for (std::size_t i = 0; i < 4; ++i) {
    overlay.lines.push_back({apex, corners[i], color});
    overlay.lines.push_back({corners[i], corners[(i + 1) % 4], color});
  }
}

struct OverlayLayer::Actors {
  vtkRenderer* renderer = nullptr;
  Part thin;
  Part thick;
  Part markers;
  Part meshes;
  Part solids;
};

OverlayLayer::OverlayLayer(vtkRenderer* renderer) : actors_(std::make_unique<Actors>()) {
  actors_->renderer = renderer;
  actors_->thin.actor->GetProperty()->SetLineWidth(1.5F);
  actors_->thick.actor->GetProperty()->SetLineWidth(6.0F);
  actors_->markers.actor->GetProperty()->SetPointSize(9.0F);
  actors_->markers.actor->GetProperty()->SetRenderPointsAsSpheres(true);
  actors_->meshes.actor->GetProperty()->SetOpacity(0.55);
  actors_->solids.actor->GetProperty()->SetOpacity(0.45);  // the arm's bulk without hiding the map and paths behind it
  for (Part* p : {&actors_->thin, &actors_->thick, &actors_->markers, &actors_->meshes, &actors_->solids}) {
    p->actor->SetVisibility(false);
    renderer->AddActor(p->actor);
  }
}

OverlayLayer::~OverlayLayer() {
  for (Part* p : {&actors_->thin, &actors_->thick, &actors_->markers, &actors_->meshes, &actors_->solids}) {
    actors_->renderer->RemoveActor(p->actor);
  }
}

void OverlayLayer::set(const SceneOverlay& overlay) {
  current_ = overlay;
  setLines(actors_->thin, overlay.lines);
  setLines(actors_->thick, overlay.thickLines);
  {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    auto colors = colorArray();
    for (const auto& m : overlay.markers) {
      const vtkIdType id = points->InsertNextPoint(m.position.x(), m.position.y(), m.position.z());
      cells->InsertNextCell(1, &id);
      colors->InsertNextTuple3(m.color.r, m.color.g, m.color.b);
    }
    Part& part = actors_->markers;
    part.data->Initialize();
    part.data->SetPoints(points);
    part.data->SetVerts(cells);
    part.data->GetPointData()->SetScalars(colors);
    part.data->Modified();
    part.actor->SetVisibility(!overlay.markers.empty());
  }
  setMeshes(actors_->meshes, overlay.meshes, meshesVisible_);
  setMeshes(actors_->solids, overlay.solids, true);
}

void OverlayLayer::setMeshesVisible(bool visible) {
  meshesVisible_ = visible;
  actors_->meshes.actor->SetVisibility(visible && !current_.meshes.empty());
}

}  // namespace pomeseg::widgets
