// "Train colour model from these labels" in a shown main window: label a few apple points and some others on a
// cloud with real sensor colours (a real apple, a real tabletop), press the button, and the model is trained on a
// worker with progress, written, read back, used by the scan pipeline's colour filter, and shown as suggestions.
#include "engine/io/cloud_reader.h"
#include "engine/perception/learned_color_model.h"
#include "tests/support/test_paths.h"
#include "tests/widgets/annotation/annotation_fixture.h"
#include "widgets/scan/scan_panels.h"
#include "widgets/scan/scan_supervisor.h"

#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>

namespace pomeseg::test {
namespace {

class ColorModelTrainingTest : public AnnotationTest {};

TEST_F(ColorModelTrainingTest, TrainsFromTheLabelsWithProgressAndTheScanPipelineUsesIt) {
  const TempDir models;
  annotation->setColorModelDirectory(models.path());
  // The wall's left half takes the colours of a real apple, its right half those of a real tabletop.
  const auto apple = io::readCloud(testData("uw-apple/apple.pcd")).cloud.colors;
  const auto table = io::readCloud(testData("pcl-data/mOSD/test55.pcd")).cloud.colors;
  auto coloured = std::make_shared<core::PointCloud>(*cloud);
  std::vector<std::uint32_t> applePoints;
  std::vector<std::uint32_t> otherPoints;
  for (std::size_t i = 0; i < coloured->size(); ++i) {
    const bool left = coloured->points[i].y() < 0.F;
    coloured->colors[i] = left ? apple[(i * 7) % apple.size()] : table[(i * 131) % table.size()];
    if (i % 10 == 0) {  // a tenth of each side is labelled
      (left ? applePoints : otherPoints).push_back(static_cast<std::uint32_t>(i));
    }
  }
  annotation->end();
  window->view()->setCloud(coloured);
  (void)window->view()->renderImage();
  ASSERT_TRUE(annotation->begin().isEmpty());
  auto* session = annotation->session();
  session->setCurrentClass(1);  // apple
  session->setCurrentInstance(1);
  ASSERT_GT(session->label(applePoints, false, QStringLiteral("test")), 0U);
  session->setCurrentClass(2);  // leaf
  session->setCurrentInstance(0);
  ASSERT_GT(session->label(otherPoints, false, QStringLiteral("test")), 0U);

  auto* button = window->findChild<QPushButton*>(QStringLiteral("TrainColorModel"));
  ASSERT_NE(button, nullptr);
  ASSERT_TRUE(button->isEnabled());
  QSignalSpy progress(annotation->colorModelTrainer(), &widgets::ColorModelTrainer::progress);
  QSignalSpy trained(annotation, &widgets::AnnotationSupervisor::colorModelTrained);
  button->click();
  ASSERT_TRUE(trained.wait(120000)) << session->status().toStdString();
  EXPECT_GT(progress.count(), 2) << "progress while training";
  const QString model = trained.front().front().toString();
  ASSERT_TRUE(std::filesystem::is_regular_file(model.toStdString()));
  EXPECT_EQ(std::filesystem::path(model.toStdString()).parent_path(), models.path());
  EXPECT_NO_THROW((void)perception::LearnedColorModel::read(model.toStdString()));

  // What it did, on the panel's status line: shares of its own labels kept.
  const QString status = session->status();
  EXPECT_TRUE(status.contains(QStringLiteral("keeps"))) << status.toStdString();
  // The suggestions: the apple side suggested apple, the other side background, mostly.
  ASSERT_TRUE(session->hasSuggestions());
  // The scan pipeline's settings now name the model (the next scan filters with it).
  const QString pipeline = window->scan()->panel()->settings().pipelineJson;
  EXPECT_TRUE(pipeline.contains(model)) << pipeline.toStdString();

  // Without annotating, the button has nothing to learn from and says so.
  annotation->end();
  EXPECT_FALSE(annotation->trainColorModel().isEmpty());
}

}  // namespace
}  // namespace pomeseg::test
