#include "engine/perception/point_search.h"

#include <algorithm>
#include <atomic>
#include <nanoflann.hpp>
#include <thread>

namespace pomeseg::perception {
namespace {

/// nanoflann's dataset interface over the finite input points.
struct Points {
  std::vector<Eigen::Vector3f> xyz;
  [[nodiscard]] std::size_t kdtree_get_point_count() const {
    return xyz.size();
  }  // NOLINT(readability-identifier-naming)
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return xyz[i][static_cast<Eigen::Index>(dim)];
  }  // NOLINT
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {  // NOLINT(readability-identifier-naming)
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Points>, Points, 3, std::uint32_t>;

}  // namespace

struct PointSearch::Impl {
  Points points;
  std::vector<std::uint32_t> original;  ///< tree index -> input index
  std::unique_ptr<Tree> tree;
};

PointSearch::PointSearch(const std::vector<Eigen::Vector3f>& points) : impl_(std::make_unique<Impl>()) {
  impl_->points.xyz.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) {
      impl_->points.xyz.push_back(points[i]);
      impl_->original.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (!impl_->points.xyz.empty()) {
    impl_->tree = std::make_unique<Tree>(3, impl_->points, nanoflann::KDTreeSingleIndexAdaptorParams(12));
    impl_->tree->buildIndex();
  }
}

PointSearch::~PointSearch() = default;

std::size_t PointSearch::size() const {
  return impl_->points.xyz.size();
}

bool PointSearch::nearest(const Eigen::Vector3f& q, std::uint32_t& index, float& squaredDistance) const {
  if (!impl_->tree || !q.allFinite()) {
    return false;
  }
  std::uint32_t found = 0;
  if (impl_->tree->knnSearch(q.data(), 1, &found, &squaredDistance) != 1) {
    return false;
  }
  index = impl_->original[found];
  return true;
}

void PointSearch::kNearest(const Eigen::Vector3f& q, int k, std::vector<std::uint32_t>& indices,
                           std::vector<float>& squaredDistances) const {
  indices.clear();
  squaredDistances.clear();
  if (!impl_->tree || !q.allFinite() || k <= 0) {
    return;
  }
  const auto want =
      static_cast<std::size_t>(std::min<std::size_t>(static_cast<std::size_t>(k), impl_->points.xyz.size()));
  indices.resize(want);
  squaredDistances.resize(want);
  const std::size_t n = impl_->tree->knnSearch(q.data(), want, indices.data(), squaredDistances.data());
  indices.resize(n);
  squaredDistances.resize(n);
  for (auto& i : indices) {
    i = impl_->original[i];
  }
}

void PointSearch::withinRadius(const Eigen::Vector3f& q, float radius, std::vector<std::uint32_t>& indices) const {
  indices.clear();
  if (!impl_->tree || !q.allFinite() || !(radius > 0.0F)) {
    return;
  }
  std::vector<std::pair<std::uint32_t, float>> matches;
  impl_->tree->radiusSearch(q.data(), radius * radius, matches, nanoflann::SearchParams(32, 0.0F, false));
  indices.reserve(matches.size());
  for (const auto& m : matches) {
    indices.push_back(impl_->original[m.first]);
  }
}

int workerCount(int threads) {
  return std::max(1, threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()));
}

void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t, std::size_t, int)>& fn) {
  const int workers = std::min<int>(workerCount(threads), static_cast<int>(std::max<std::size_t>(1, n / 256)));
  if (workers <= 1) {
    fn(0, n, 0);
    return;
  }
  std::vector<std::jthread> pool;
  const std::size_t block = (n + static_cast<std::size_t>(workers) - 1) / static_cast<std::size_t>(workers);
  for (int w = 0; w < workers; ++w) {
    const std::size_t begin = std::min(n, static_cast<std::size_t>(w) * block);
    const std::size_t end = std::min(n, begin + block);
    pool.emplace_back([&fn, begin, end, w] { fn(begin, end, w); });
  }
}

void parallelForEachItem(std::size_t n, int threads, const std::function<void(std::size_t)>& fn) {
  const int workers = std::min<int>(workerCount(threads), static_cast<int>(n));
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) {
      fn(i);
    }
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::jthread> pool;
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < n; i = next++) {
        fn(i);
      }
    });
  }
}

}  // namespace pomeseg::perception
