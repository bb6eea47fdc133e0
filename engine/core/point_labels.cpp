#include "engine/core/point_labels.h"

#include <algorithm>
#include <set>

namespace pomeseg::core {

PointLabels PointLabels::unlabelled(std::size_t n) {
  PointLabels labels;
  labels.classes.assign(n, 0);
  labels.instances.assign(n, 0);
  return labels;
}

bool PointLabels::valid() const {
  return instances.size() == classes.size() && (entropy.empty() || entropy.size() == classes.size());
}

ClassTable ClassTable::standard() {
  return ClassTable{{{0, "unlabelled", {128, 128, 128}, false},
                     {1, "apple", {220, 40, 40}, true},
                     {2, "leaf", {60, 170, 60}, false},
                     {3, "branch", {140, 90, 40}, false},
                     {4, "trellis", {90, 120, 220}, false},
                     {5, "background", {200, 200, 200}, false}}};
}

const ClassTable::Entry* ClassTable::find(std::uint16_t id) const {
  const auto it = std::find_if(entries.begin(), entries.end(), [id](const Entry& e) { return e.id == id; });
  return it == entries.end() ? nullptr : &*it;
}

const ClassTable::Entry* ClassTable::find(const std::string& name) const {
  const auto it = std::find_if(entries.begin(), entries.end(), [&name](const Entry& e) { return e.name == name; });
  return it == entries.end() ? nullptr : &*it;
}

std::optional<std::string> ClassTable::problem() const {
  std::set<std::uint16_t> ids;
  std::set<std::string> names;
  for (const auto& e : entries) {
    if (e.name.empty()) {
      return "class " + std::to_string(e.id) + " has no name";
    }
    if (!ids.insert(e.id).second) {
      return "class id " + std::to_string(e.id) + " appears twice";
    }
    if (!names.insert(e.name).second) {
      return "class name '" + e.name + "' appears twice";
    }
  }
  if (ids.count(0) == 0) {
    return "no class 0 (unlabelled)";
  }
  return std::nullopt;
}

}  // namespace pomeseg::core
