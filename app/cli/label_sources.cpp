#include "app/cli/label_sources.h"

#include "engine/annotation/run_labels.h"
#include "engine/core/error.h"
#include "engine/io/label_files.h"

namespace pomeseg::cli {

core::ClassTable classTableOption(const std::string& file) {
  return file.empty() ? core::ClassTable::standard() : io::readClassTable(file);
}

core::PointLabels loadLabels(const std::filesystem::path& source, const core::ClassTable& table,
                             std::optional<std::size_t> points) {
  if (std::filesystem::is_directory(source)) {
    return annotation::pointEstimateLabels(source, table).labels;
  }
  if (source.extension() == ".label") {
    if (!points) {
      throw core::InputError(source.string(),
                             "a .label file has no points of its own: compare it with a labelled "
                             "cloud or run (the other side), or export its cloud with it");
    }
    return io::readSemanticKittiLabels(source, *points, table);
  }
  // NaN points keep their labels: an organised cloud's .label counts every point.
  io::LabelledCloud labelled = io::readLabelledCloud(source, table, true);
  if (!labelled.hadLabels) {
    throw core::InputError(source.string(), io::kNoClassFieldMessage);
  }
  return std::move(labelled.labels);
}

}  // namespace pomeseg::cli
