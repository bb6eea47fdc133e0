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

}  // namespace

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
};

OverlayLayer::OverlayLayer(vtkRenderer* renderer) : actors_(std::make_unique<Actors>()) {
  actors_->renderer = renderer;
  actors_->thin.actor->GetProperty()->SetLineWidth(1.5F);
  actors_->thick.actor->GetProperty()->SetLineWidth(6.0F);
  actors_->markers.actor->GetProperty()->SetPointSize(9.0F);
  actors_->markers.actor->GetProperty()->SetRenderPointsAsSpheres(true);
  actors_->meshes.actor->GetProperty()->SetOpacity(0.55);
  for (Part* p : {&actors_->thin, &actors_->thick, &actors_->markers, &actors_->meshes}) {
    p->actor->SetVisibility(false);
    renderer->AddActor(p->actor);
  }
}

OverlayLayer::~OverlayLayer() {
  for (Part* p : {&actors_->thin, &actors_->thick, &actors_->markers, &actors_->meshes}) {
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
  {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    auto colors = colorArray();
    for (const auto& mesh : overlay.meshes) {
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
    Part& part = actors_->meshes;
    part.data->Initialize();
    part.data->SetPoints(points);
    part.data->SetPolys(cells);
    part.data->GetPointData()->SetScalars(colors);
    part.data->Modified();
    part.actor->SetVisibility(meshesVisible_ && !overlay.meshes.empty());
  }
}

void OverlayLayer::setMeshesVisible(bool visible) {
  meshesVisible_ = visible;
  actors_->meshes.actor->SetVisibility(visible && !current_.meshes.empty());
}

}  // namespace pomeseg::widgets
