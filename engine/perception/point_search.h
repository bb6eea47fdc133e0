/// @brief PointSearch: nearest-neighbour queries over a fixed point set (nanoflann kd-tree), safe and parallel.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace pomeseg::perception {

/// Non-finite points of the input are left out of the tree (indices still refer to the input),
/// and non-finite queries find nothing (PCL's FLANN search, built with assertions on Debian, would
/// abort on them; nanoflann is also allocation-free per query, ~3x faster here).
///
/// Threading: immutable after construction; queries may run on many threads at once.
class PointSearch {
 public:
  explicit PointSearch(const std::vector<Eigen::Vector3f>& points);
  ~PointSearch();
  PointSearch(const PointSearch&) = delete;
  PointSearch& operator=(const PointSearch&) = delete;

  [[nodiscard]] std::size_t size() const;
  /// The nearest input point to q; false when the set is empty or q is not finite.
  bool nearest(const Eigen::Vector3f& q, std::uint32_t& index, float& squaredDistance) const;
  /// Up to k nearest input points (closest first).
  void kNearest(const Eigen::Vector3f& q, int k, std::vector<std::uint32_t>& indices,
                std::vector<float>& squaredDistances) const;
  /// The input points within `radius` of q (any order); empty when q is not finite.
  void withinRadius(const Eigen::Vector3f& q, float radius, std::vector<std::uint32_t>& indices) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs fn(begin, end, worker) over [0, n) split into contiguous blocks on up to `threads`
/// workers (0 = all cores); returns when all are done.
void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t, std::size_t, int)>& fn);

/// Runs fn(i) for every i in [0, n) on up to `threads` workers (0 = all cores), each worker taking the next item when
/// it is free: for a few items of uneven cost (parallelFor splits into blocks of at least 256). Returns when all are
/// done; fn must not throw.
void parallelForEachItem(std::size_t n, int threads, const std::function<void(std::size_t)>& fn);

/// Worker count parallelFor uses for `threads` (0 = all cores).
[[nodiscard]] int workerCount(int threads);

}  // namespace pomeseg::perception
