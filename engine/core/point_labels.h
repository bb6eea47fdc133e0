/// @brief PointLabels and ClassTable: per-point semantic class and instance ids (the annotation and export value
/// types).
#pragma once

#include "engine/core/point_cloud.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::core {

/// One entry per point, in the cloud's order. Class 0 is "unlabelled"; instance 0 is "no
/// instance" (stuff such as leaves, or not yet assigned). Both fit in 16 bits (SemanticKITTI).
/// `entropy` (bits, per point) is empty when unknown.
///
/// Threading: a plain value.
struct PointLabels {
  std::vector<std::uint16_t> classes;
  std::vector<std::uint16_t> instances;
  std::vector<float> entropy;

  [[nodiscard]] std::size_t size() const { return classes.size(); }
  /// `n` points, all unlabelled, no entropy.
  [[nodiscard]] static PointLabels unlabelled(std::size_t n);
  /// True when instances (and entropy, if any) have one entry per class entry.
  [[nodiscard]] bool valid() const;
  friend bool operator==(const PointLabels&, const PointLabels&) = default;
};

/// The classes a dataset uses: id, name, display colour, and whether its objects are instances.
struct ClassTable {
  struct Entry {
    std::uint16_t id = 0;
    std::string name;
    Rgb8 color;
    bool things = false;  ///< countable objects with instance ids (apples); false: stuff
  };
  std::vector<Entry> entries;

  /// unlabelled 0, apple 1, leaf 2, branch 3, trellis 4 (posts and wires), background 5.
  [[nodiscard]] static ClassTable standard();
  [[nodiscard]] const Entry* find(std::uint16_t id) const;
  [[nodiscard]] const Entry* find(const std::string& name) const;
  /// Why the table is unusable (duplicate ids or names, empty name, no id 0), or nullopt.
  [[nodiscard]] std::optional<std::string> problem() const;
};

}  // namespace pomeseg::core
