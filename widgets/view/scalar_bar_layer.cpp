#include "widgets/view/scalar_bar_layer.h"

#include "widgets/view/palette_table.h"

#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

namespace pomeseg::widgets {

struct ScalarBarLayer::Parts {
  vtkRenderer* renderer = nullptr;
  vtkNew<vtkLookupTable> table;
  vtkNew<vtkScalarBarActor> bar;
};

ScalarBarLayer::ScalarBarLayer(vtkRenderer* renderer) : parts_(std::make_unique<Parts>()) {
  parts_->renderer = renderer;
  vtkScalarBarActor* bar = parts_->bar;
  bar->SetLookupTable(parts_->table);
  bar->SetOrientationToVertical();
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%-#6.3g");
  bar->SetPosition(0.84, 0.12);  // right edge, clear of the orientation axes (bottom left)
  bar->SetPosition2(0.12, 0.76);
  bar->SetBarRatio(0.3);
  bar->UnconstrainedFontSizeOn();
  for (vtkTextProperty* text : {bar->GetTitleTextProperty(), bar->GetLabelTextProperty()}) {
    text->SetColor(0.92, 0.92, 0.92);
    text->SetFontSize(13);
    text->ShadowOff();
    text->ItalicOff();
    text->BoldOff();
  }
  bar->GetTitleTextProperty()->SetFontSize(14);
  bar->SetVisibility(0);
  bar->PickableOff();
  renderer->AddViewProp(bar);
}

ScalarBarLayer::~ScalarBarLayer() {
  parts_->renderer->RemoveViewProp(parts_->bar);
}

void ScalarBarLayer::set(const std::optional<ScalarBarSpec>& spec) {
  if (spec == spec_) {
    return;  // called before every frame: the table and title change only with the spec
  }
  spec_ = spec;
  if (!spec) {
    parts_->bar->SetVisibility(0);
    return;
  }
  vtkLookupTable* table = parts_->table;
  fillPaletteTable(table, spec->palette);
  const double high = spec->high > spec->low ? spec->high : spec->low + 1e-9;  // a flat range still draws
  table->SetTableRange(spec->low, high);
  table->Modified();
  // A long title breaks before its unit ("surface std\n(mm)"): the bar sits at the view's right edge, and a title
  // wider than the bar would be cut there in a narrow view.
  QString text = spec->title;
  if (const auto unit = text.lastIndexOf(QStringLiteral(" (")); unit > 0 && text.size() > 12) {
    text[unit] = QLatin1Char('\n');
  }
  const QByteArray title = text.toUtf8();
  parts_->bar->SetTitle(title.constData());
  parts_->bar->SetVisibility(1);
}

}  // namespace pomeseg::widgets
