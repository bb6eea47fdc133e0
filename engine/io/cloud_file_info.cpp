#include "engine/io/cloud_file_info.h"

#include <algorithm>

namespace pomeseg::io {

const char* formatName(CloudFormat format) {
  return format == CloudFormat::Pcd ? "pcd" : "ply";
}

bool CloudFileInfo::hasField(const std::string& name) const {
  return std::any_of(fields.begin(), fields.end(), [&](const FieldInfo& f) { return f.name == name; });
}

std::uint64_t CloudFileInfo::pointStep() const {
  std::uint64_t step = 0;
  for (const auto& f : fields) {
    step += static_cast<std::uint64_t>(f.size) * f.count;
  }
  return step;
}

}  // namespace pomeseg::io
