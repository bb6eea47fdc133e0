#include "engine/sim/ray_caster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace pomeseg::sim {
namespace {

constexpr float kEpsilon = 1e-5F;
constexpr std::uint32_t kLeafSize = 4;

float intersectEllipsoid(const Shape& s, const Ray& ray) {
  const Eigen::Vector3f inv = s.radii.cwiseInverse();
  const Eigen::Vector3f o = (s.axes.transpose() * (ray.origin - s.a)).cwiseProduct(inv);
  const Eigen::Vector3f d = (s.axes.transpose() * ray.direction).cwiseProduct(inv);
  const float a = d.dot(d);
  const float b = o.dot(d);
  const float c = o.dot(o) - 1.F;
  const float disc = b * b - a * c;
  if (disc < 0.F) {
    return -1.F;
  }
  const float root = std::sqrt(disc);
  float t = (-b - root) / a;
  if (t <= kEpsilon) {
    t = (-b + root) / a;
  }
  return t > kEpsilon ? t : -1.F;
}

float intersectCapsule(const Shape& s, const Ray& ray) {
  const Eigen::Vector3f ba = s.b - s.a;
  const Eigen::Vector3f oa = ray.origin - s.a;
  const float baba = ba.dot(ba);
  const float bard = ba.dot(ray.direction);
  const float baoa = ba.dot(oa);
  const float rdoa = ray.direction.dot(oa);
  const float oaoa = oa.dot(oa);
  const float r2 = s.radius * s.radius;
  const float a = baba - bard * bard;
  if (a > 1e-12F * baba) {
    const float b = baba * rdoa - baoa * bard;
    const float c = baba * oaoa - baoa * baoa - r2 * baba;
    const float h = b * b - a * c;
    if (h < 0.F) {
      return -1.F;
    }
    const float t = (-b - std::sqrt(h)) / a;
    const float y = baoa + t * bard;
    if (y > 0.F && y < baba && t > kEpsilon) {
      return t;
    }
  }
  // End caps (hemispheres): the nearer one along the axis first, then the other.
  float best = -1.F;
  for (const Eigen::Vector3f& centre : {s.a, s.b}) {
    const Eigen::Vector3f oc = ray.origin - centre;
    const float b = ray.direction.dot(oc);
    const float c = oc.dot(oc) - r2;
    const float h = b * b - c;
    if (h > 0.F) {
      const float t = -b - std::sqrt(h);
      if (t > kEpsilon && (best < 0.F || t < best)) {
        best = t;
      }
    }
  }
  return best;
}

float intersectDisc(const Shape& s, const Ray& ray) {
  const Eigen::Vector3f n = s.axes.col(2);
  const float denom = ray.direction.dot(n);
  if (std::abs(denom) < 1e-8F) {
    return -1.F;
  }
  const float t = (s.a - ray.origin).dot(n) / denom;
  if (t <= kEpsilon) {
    return -1.F;
  }
  const Eigen::Vector3f q = ray.origin + t * ray.direction - s.a;
  const float u = q.dot(s.axes.col(0)) / s.radii.x();
  const float v = q.dot(s.axes.col(1)) / s.radii.y();
  if (s.kind == ShapeKind::Rectangle) {
    return std::abs(u) <= 1.F && std::abs(v) <= 1.F ? t : -1.F;
  }
  return u * u + v * v <= 1.F ? t : -1.F;
}

/// Ray data for box tests: origin, inverse direction and which box corner is "near" per axis.
struct RayBoxData {
  float o[3];
  float inv[3];
  int nearIsHi[3];
};

/// Slab test against [lo, hi]: true when the ray enters the box before tMax (enter returns the
/// entry distance, negative when the origin is inside).
[[gnu::always_inline]] inline bool slab(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const RayBoxData& r,
                                        float tMax, float& enter) {
  const float* l = lo.data();
  const float* h = hi.data();
  float tNear = -1e30F;
  float tFar = 1e30F;
  for (int k = 0; k < 3; ++k) {
    const float nearPlane = r.nearIsHi[k] != 0 ? h[k] : l[k];
    const float farPlane = r.nearIsHi[k] != 0 ? l[k] : h[k];
    tNear = std::max(tNear, (nearPlane - r.o[k]) * r.inv[k]);
    tFar = std::min(tFar, (farPlane - r.o[k]) * r.inv[k]);
  }
  enter = tNear;
  return tNear <= tFar && tFar >= 0.F && tNear <= tMax;
}

}  // namespace

float intersectShape(const Shape& shape, const Ray& ray) {
  switch (shape.kind) {
    case ShapeKind::Ellipsoid:
      return intersectEllipsoid(shape, ray);
    case ShapeKind::Capsule:
      return intersectCapsule(shape, ray);
    case ShapeKind::EllipticDisc:
    case ShapeKind::Rectangle:
      return intersectDisc(shape, ray);
  }
  return -1.F;
}

void describeHit(const Shape& s, const Ray& ray, float t, Hit& hit) {
  hit.t = t;
  hit.object = s.object;
  hit.point = ray.origin + t * ray.direction;
  switch (s.kind) {
    case ShapeKind::Ellipsoid: {
      hit.local = s.axes.transpose() * (hit.point - s.a);
      const Eigen::Vector3f gradient = hit.local.cwiseQuotient(s.radii.cwiseAbs2());
      hit.normal = (s.axes * gradient).normalized();
      break;
    }
    case ShapeKind::Capsule: {
      const Eigen::Vector3f ba = s.b - s.a;
      const float h = std::clamp((hit.point - s.a).dot(ba) / ba.squaredNorm(), 0.F, 1.F);
      hit.normal = (hit.point - (s.a + h * ba)).normalized();
      hit.local = hit.point;
      break;
    }
    case ShapeKind::EllipticDisc:
    case ShapeKind::Rectangle: {
      const Eigen::Vector3f q = hit.point - s.a;
      hit.local = Eigen::Vector3f(q.dot(s.axes.col(0)), q.dot(s.axes.col(1)), 0.F);
      hit.normal = s.axes.col(2);
      break;
    }
  }
  if (hit.normal.dot(ray.direction) > 0.F) {
    hit.normal = -hit.normal;
  }
}

RayCaster::RayCaster(const Scene& scene) : scene_(scene) {
  const auto n = static_cast<std::uint32_t>(scene.shapes.size());
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0U);
  std::vector<Eigen::Vector3f> lo(n);
  std::vector<Eigen::Vector3f> hi(n);
  std::vector<Eigen::Vector3f> centre(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    shapeBounds(scene.shapes[i], lo[i], hi[i]);
    centre[i] = 0.5F * (lo[i] + hi[i]);
  }
  nodes_.reserve(2 * n / kLeafSize + 2);
  if (n > 0) {
    build(0, n, lo, hi, centre);
  }
}

std::uint32_t RayCaster::build(std::uint32_t begin, std::uint32_t end, std::vector<Eigen::Vector3f>& lo,
                               std::vector<Eigen::Vector3f>& hi, std::vector<Eigen::Vector3f>& centre) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  Eigen::Vector3f boxLo = Eigen::Vector3f::Constant(1e30F);
  Eigen::Vector3f boxHi = Eigen::Vector3f::Constant(-1e30F);
  Eigen::Vector3f cLo = boxLo;
  Eigen::Vector3f cHi = boxHi;
  for (std::uint32_t i = begin; i < end; ++i) {
    const std::uint32_t s = order_[i];
    boxLo = boxLo.cwiseMin(lo[s]);
    boxHi = boxHi.cwiseMax(hi[s]);
    cLo = cLo.cwiseMin(centre[s]);
    cHi = cHi.cwiseMax(centre[s]);
  }
  nodes_[index].lo = boxLo;
  nodes_[index].hi = boxHi;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  // Surface-area heuristic over 12 bins per axis; falls back to a median split on flat bins.
  constexpr int kBins = 12;
  const auto area = [](const Eigen::Vector3f& l, const Eigen::Vector3f& h) {
    const Eigen::Vector3f e = (h - l).cwiseMax(0.F);
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  };
  float bestCost = std::numeric_limits<float>::infinity();
  int bestAxis = -1;
  int bestSplit = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const float extent = cHi[axis] - cLo[axis];
    if (extent <= 1e-9F) {
      continue;
    }
    std::array<Eigen::Vector3f, kBins> binLo;
    std::array<Eigen::Vector3f, kBins> binHi;
    std::array<std::uint32_t, kBins> binCount{};
    binLo.fill(Eigen::Vector3f::Constant(1e30F));
    binHi.fill(Eigen::Vector3f::Constant(-1e30F));
    for (std::uint32_t i = begin; i < end; ++i) {
      const std::uint32_t s = order_[i];
      const int b = std::min(kBins - 1, static_cast<int>((centre[s][axis] - cLo[axis]) / extent * kBins));
      binLo[static_cast<std::size_t>(b)] = binLo[static_cast<std::size_t>(b)].cwiseMin(lo[s]);
      binHi[static_cast<std::size_t>(b)] = binHi[static_cast<std::size_t>(b)].cwiseMax(hi[s]);
      ++binCount[static_cast<std::size_t>(b)];
    }
    std::array<float, kBins> rightArea{};
    std::array<std::uint32_t, kBins> rightCount{};
    Eigen::Vector3f accLo = Eigen::Vector3f::Constant(1e30F);
    Eigen::Vector3f accHi = Eigen::Vector3f::Constant(-1e30F);
    std::uint32_t acc = 0;
    for (int b = kBins - 1; b > 0; --b) {
      accLo = accLo.cwiseMin(binLo[static_cast<std::size_t>(b)]);
      accHi = accHi.cwiseMax(binHi[static_cast<std::size_t>(b)]);
      acc += binCount[static_cast<std::size_t>(b)];
      rightArea[static_cast<std::size_t>(b)] = area(accLo, accHi);
      rightCount[static_cast<std::size_t>(b)] = acc;
    }
    accLo = Eigen::Vector3f::Constant(1e30F);
    accHi = Eigen::Vector3f::Constant(-1e30F);
    acc = 0;
    for (int b = 0; b < kBins - 1; ++b) {
      accLo = accLo.cwiseMin(binLo[static_cast<std::size_t>(b)]);
      accHi = accHi.cwiseMax(binHi[static_cast<std::size_t>(b)]);
      acc += binCount[static_cast<std::size_t>(b)];
      const std::uint32_t right = rightCount[static_cast<std::size_t>(b) + 1];
      if (acc == 0 || right == 0) {
        continue;
      }
      const float cost = area(accLo, accHi) * static_cast<float>(acc) +
                         rightArea[static_cast<std::size_t>(b) + 1] * static_cast<float>(right);
      if (cost < bestCost) {
        bestCost = cost;
        bestAxis = axis;
        bestSplit = b;
      }
    }
  }
  std::uint32_t mid = begin + (end - begin) / 2;
  if (bestAxis >= 0) {
    const float extent = cHi[bestAxis] - cLo[bestAxis];
    const auto split = std::partition(order_.begin() + begin, order_.begin() + end, [&](std::uint32_t s) {
      return std::min(kBins - 1, static_cast<int>((centre[s][bestAxis] - cLo[bestAxis]) / extent * kBins)) <= bestSplit;
    });
    mid = static_cast<std::uint32_t>(split - order_.begin());
  }
  if (mid == begin || mid == end) {
    int axis = 0;
    (cHi - cLo).maxCoeff(&axis);
    mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) { return centre[a][axis] < centre[b][axis]; });
  }
  build(begin, mid, lo, hi, centre);  // left child is index + 1
  const std::uint32_t right = build(mid, end, lo, hi, centre);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

std::optional<Hit> RayCaster::intersect(const Ray& ray) const {
  float best = ray.tMax;
  std::int64_t bestShape = -1;
  std::int64_t bestPlane = -1;
  for (std::size_t p = 0; p < scene_.planes.size(); ++p) {
    const Plane& plane = scene_.planes[p];
    const float denom = ray.direction.dot(plane.normal);
    if (std::abs(denom) > 1e-8F) {
      const float t = (plane.point - ray.origin).dot(plane.normal) / denom;
      if (t > kEpsilon && t < best) {
        best = t;
        bestPlane = static_cast<std::int64_t>(p);
      }
    }
  }
  if (!nodes_.empty()) {
    RayBoxData box{};
    for (int k = 0; k < 3; ++k) {  // no exact zeros: keep the slab test free of 0 * inf
      const float d = std::abs(ray.direction[k]) < 1e-12F ? 1e-12F : ray.direction[k];
      box.o[k] = ray.origin[k];
      box.inv[k] = 1.F / d;
      box.nearIsHi[k] = d < 0.F ? 1 : 0;
    }
    // Each stack entry is a node whose box the ray enters at `enter`; boxes are tested once, when
    // pushed, and skipped when popped if a nearer hit has been found meanwhile.
    struct Entry {
      std::uint32_t node;
      float enter;
    };
    std::array<Entry, 64> stack{};
    int top = 0;
    float rootEnter = 0.F;
    if (slab(nodes_[0].lo, nodes_[0].hi, box, best, rootEnter)) {
      stack[top++] = {0, rootEnter};
    }
    while (top > 0) {
      const Entry entry = stack[--top];
      if (entry.enter > best) {
        continue;
      }
      const Node& node = nodes_[entry.node];
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
          const float t = intersectShape(scene_.shapes[order_[i]], ray);
          if (t > 0.F && t < best) {
            best = t;
            bestShape = order_[i];
            bestPlane = -1;
          }
        }
        continue;
      }
      const std::uint32_t left = entry.node + 1;
      const std::uint32_t right = node.first;
      float tl = 0.F;
      float tr = 0.F;
      const bool hitLeft = slab(nodes_[left].lo, nodes_[left].hi, box, best, tl);
      const bool hitRight = slab(nodes_[right].lo, nodes_[right].hi, box, best, tr);
      if (hitLeft && hitRight) {  // the nearer child is popped first
        if (tl < tr) {
          stack[top++] = {right, tr};
          stack[top++] = {left, tl};
        } else {
          stack[top++] = {left, tl};
          stack[top++] = {right, tr};
        }
      } else if (hitLeft) {
        stack[top++] = {left, tl};
      } else if (hitRight) {
        stack[top++] = {right, tr};
      }
    }
  }
  if (bestShape < 0 && bestPlane < 0) {
    return std::nullopt;
  }
  Hit hit;
  if (bestShape >= 0) {
    describeHit(scene_.shapes[static_cast<std::size_t>(bestShape)], ray, best, hit);
  } else {
    const Plane& plane = scene_.planes[static_cast<std::size_t>(bestPlane)];
    hit.t = best;
    hit.object = plane.object;
    hit.point = ray.origin + best * ray.direction;
    hit.normal = plane.normal.dot(ray.direction) > 0.F ? Eigen::Vector3f(-plane.normal) : plane.normal;
    hit.local = hit.point;
  }
  return hit;
}

}  // namespace pomeseg::sim
