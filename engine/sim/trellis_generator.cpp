#include "engine/sim/trellis_generator.h"

#include "engine/core/error.h"
#include "engine/core/random.h"
#include "engine/sim/materials.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pomeseg::sim {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

struct Segment {
  Vector3d a;
  Vector3d b;
  double radius;
};

class Builder {
 public:
  Builder(const SceneSpec& spec, std::uint64_t seed) : spec_(spec), rng_(seed) {
    scene_.name = spec.name;
    scene_.seed = seed;
  }

  Scene build() {
    if (spec_.trellis) {
      planStructure();
    }
    placeApples();  // apples get the first object ids (1..A), so an apple's label is its id
    for (const Planned& p : planned_) {
      capsule(addObject(p.cls, p.material, p.name), p.a, p.b, p.radius);
    }
    fruitingSpurs();
    leaves();
    if (spec_.board) {
      calibrationBoard(*spec_.board);
    }
    background();
    return std::move(scene_);
  }

 private:
  std::uint32_t addObject(ObjectClass cls, Material material, std::string name) {
    if (scene_.objects.size() >= 65535) {
      throw core::InputError("scene '" + spec_.name + "'", "more than 65535 objects: labels are 16-bit");
    }
    material.textureSeed = static_cast<std::uint32_t>(rng_.next());
    scene_.objects.push_back({static_cast<std::uint16_t>(scene_.objects.size() + 1), cls, material, std::move(name)});
    return static_cast<std::uint32_t>(scene_.objects.size() - 1);
  }

  void capsule(std::uint32_t object, const Vector3d& a, const Vector3d& b, double radius) {
    Shape s;
    s.kind = ShapeKind::Capsule;
    s.a = a.cast<float>();
    s.b = b.cast<float>();
    s.radius = static_cast<float>(radius);
    s.object = object;
    scene_.shapes.push_back(s);
  }

  Vector3f hsv(double hueDegrees, double saturation, double value) const {
    return albedoFromHsv(static_cast<float>(hueDegrees), static_cast<float>(saturation), static_cast<float>(value));
  }

  Vector3f tint(const Vector3f& base, double amount) {
    const float k = static_cast<float>(1.0 + rng_.uniform(-amount, amount));
    return (base * k).cwiseMin(1.F);
  }

  // ---- structure: posts, wires, leaders and laterals ----------------------------------------------
  struct Planned {
    ObjectClass cls;
    Material material;
    std::string name;
    Vector3d a;
    Vector3d b;
    double radius;
  };

  void planStructure() {
    const double y0 = spec_.centreY - spec_.width / 2;
    const double y1 = spec_.centreY + spec_.width / 2;
    const double top = spec_.bottomZ + spec_.height;
    if (spec_.posts) {
      for (const double y : {y0, y1}) {
        Material wood = makeMaterial(Pattern::Wood, tint({0.33F, 0.25F, 0.16F}, 0.1), 0.1F);
        planned_.push_back({ObjectClass::Post,
                            wood,
                            y < spec_.centreY ? "post left" : "post right",
                            {spec_.planeX + 0.01, y, spec_.groundZ},
                            {spec_.planeX + 0.01, y, top + 0.08},
                            0.05});
        obstacles_.push_back({planned_.back().a, planned_.back().b, 0.05});
      }
    }
    for (int i = 0; i < spec_.wires; ++i) {
      const double z = spec_.bottomZ + (i + 0.5) * spec_.height / spec_.wires;
      wireHeights_.push_back(z);
      Material metal = makeMaterial(Pattern::Metal, {0.42F, 0.43F, 0.45F}, 0.F);
      planned_.push_back({ObjectClass::Wire,
                          metal,
                          "wire " + std::to_string(i + 1),
                          {spec_.planeX + 0.015, y0, z},
                          {spec_.planeX + 0.015, y1, z},
                          0.0018});
    }
    for (int t = 0; t < spec_.trees; ++t) {
      const double y = y0 + (t + 0.5) * spec_.width / spec_.trees + rng_.uniform(-0.04, 0.04);
      Material bark = makeMaterial(Pattern::Bark, tint({0.13F, 0.085F, 0.055F}, 0.15), 0.2F);
      const Vector3d foot(spec_.planeX - 0.025, y, spec_.groundZ);
      const Vector3d tip(spec_.planeX - 0.03 + rng_.uniform(-0.02, 0.02), y + rng_.uniform(-0.05, 0.05), top);
      planned_.push_back({ObjectClass::Branch, bark, "leader " + std::to_string(t + 1), foot, tip, 0.022});
      obstacles_.push_back({foot, tip, 0.022});
      foliage_.push_back({foot + 0.45 * (tip - foot), tip, 0.022});
      for (const double z : wireHeights_) {
        for (const double side : {-1.0, 1.0}) {
          const double length = rng_.uniform(0.22, 0.38);
          const double alongLeader = (z - foot.z()) / (tip.z() - foot.z());
          const Vector3d start = foot + alongLeader * (tip - foot);
          const Vector3d end(spec_.planeX - 0.04 + rng_.uniform(-0.03, 0.02), start.y() + side * length,
                             z + rng_.uniform(-0.06, 0.02));
          const double radius = rng_.uniform(0.007, 0.011);
          planned_.push_back({ObjectClass::Branch, bark, "lateral", start, end, radius});
          obstacles_.push_back({start, end, radius});
          foliage_.push_back({start, end, radius});
        }
      }
    }
  }

  // ---- apples: singles and touching clusters ---------------------------------------------------
  Pattern pickColour() {
    const double total = spec_.redShare + spec_.bicolourShare + spec_.greenShare;
    const double u = rng_.uniform(0.0, total);
    return u < spec_.redShare                         ? Pattern::RedApple
           : u < spec_.redShare + spec_.bicolourShare ? Pattern::BicolourApple
                                                      : Pattern::GreenApple;
  }

  Material appleMaterial(Pattern pattern) {
    Material m;
    m.pattern = pattern;
    // Skin colours drawn in HSV (docs/simulator.md, "Colours": calibrated with `pomeseg-cli color-stats` against
    // real Fuji images on tuning seeds): red cultivars, yellow-green skin with a blush of varying extent, green fruit.
    switch (pattern) {
      case Pattern::RedApple:
        m.base = hsv(rng_.normal(358.0, 7.0), rng_.uniform(0.72, 0.92), rng_.uniform(0.55, 0.8));
        break;
      case Pattern::BicolourApple:
        m.base = hsv(rng_.normal(48.0, 8.0), rng_.uniform(0.45, 0.75), rng_.uniform(0.7, 0.92));
        m.blush = hsv(rng_.normal(356.0, 9.0), rng_.uniform(0.5, 0.85), rng_.uniform(0.55, 0.8));
        m.blushCoverage = static_cast<float>(rng_.uniform(0.3, 0.9));
        break;
      default:
        m.base = hsv(rng_.normal(78.0, 9.0), rng_.uniform(0.45, 0.7), rng_.uniform(0.55, 0.82));
        break;
    }
    if (rng_.bernoulli(0.15)) {
      m.russet = static_cast<float>(rng_.uniform(0.1, 0.4));
    }
    const double azimuth = rng_.uniform(0.0, 2.0 * std::numbers::pi);
    m.blushDirection =
        Vector3f(static_cast<float>(-0.7 * std::cos(azimuth) - 0.3), static_cast<float>(0.7 * std::sin(azimuth)), 0.5F)
            .normalized();
    return m;
  }

  static double segmentDistance(const Segment& s, const Vector3d& p) {
    const Vector3d ab = s.b - s.a;
    const double t = std::clamp((p - s.a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    return (p - (s.a + t * ab)).norm();
  }

  /// True when a sphere at c with radius r would cut into a planned branch, post or leader.
  bool hitsStructure(const Vector3d& c, double r) const {
    return std::any_of(obstacles_.begin(), obstacles_.end(),
                       [&](const Segment& s) { return segmentDistance(s, c) < r + s.radius + 0.002; });
  }

  bool overlapsApple(const Vector3d& c, double r, double gap) const {
    return std::any_of(scene_.apples.begin(), scene_.apples.end(),
                       [&](const AppleTruth& a) { return (a.centre - c).norm() < a.radius + r + gap; });
  }

  void addApple(const Vector3d& centre, double radius, Pattern pattern, int cluster) {
    const std::uint32_t o =
        addObject(ObjectClass::Apple, appleMaterial(pattern), "apple " + std::to_string(scene_.apples.size() + 1));
    Shape s;
    s.kind = ShapeKind::Ellipsoid;
    s.a = centre.cast<float>();
    // Slightly flattened along the apple's axis, which tilts a little from vertical.
    const double e = rng_.uniform(0.0, spec_.ellipticity);
    const Vector3d radii(radius * (1.0 + e / 3), radius * (1.0 + e / 3 - rng_.uniform(0.0, e / 3)),
                         radius * (1.0 - 2 * e / 3));
    s.radii = radii.cast<float>();
    const Eigen::Matrix3d axes = (Eigen::AngleAxisd(rng_.uniform(0, 2 * std::numbers::pi), Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(rng_.uniform(-0.35, 0.35), Vector3d::UnitX()))
                                     .toRotationMatrix();
    s.axes = axes.cast<float>();
    s.object = o;
    scene_.shapes.push_back(s);
    AppleTruth truth;
    truth.instanceId = scene_.objects[o].instanceId;
    truth.centre = centre;
    truth.radii = radii;
    truth.radius = radii.mean();
    truth.shape = static_cast<std::uint32_t>(scene_.shapes.size() - 1);
    truth.cluster = cluster;
    scene_.apples.push_back(truth);
  }

  /// A point on the canopy where fruit hangs: below a wire, on the camera side of the trellis.
  Vector3d spurPoint() {
    const double y = rng_.uniform(spec_.centreY - spec_.width / 2 + 0.1, spec_.centreY + spec_.width / 2 - 0.1);
    double z = spec_.bottomZ + rng_.uniform(0.1, spec_.height - 0.05);
    if (!wireHeights_.empty()) {
      const double wire =
          wireHeights_[static_cast<std::size_t>(rng_.integer(0, static_cast<std::int64_t>(wireHeights_.size()) - 1))];
      z = wire - rng_.uniform(0.0, 0.03);
    }
    return {spec_.planeX - rng_.uniform(spec_.depthMin, spec_.depthMax), y, z};
  }

  void placeApples() {
    for (const AppleSpec& a : spec_.extraApples) {
      const Pattern p = a.color == "green"      ? Pattern::GreenApple
                        : a.color == "bicolour" ? Pattern::BicolourApple
                                                : Pattern::RedApple;
      addApple(a.centre, a.radius, p, -1);
      spurs_.push_back({a.centre + Vector3d(0, 0, a.radius), a.centre + Vector3d(0, 0, a.radius + 0.03), 0.002});
    }
    int placed = 0;
    int cluster = 0;
    int attempts = 0;
    while (placed < spec_.appleCount) {
      if (++attempts > 200 * (spec_.appleCount + 1)) {
        throw core::InputError("scene '" + spec_.name + "'", "no room for " + std::to_string(spec_.appleCount) +
                                                                 " apples on the trellis (placed " +
                                                                 std::to_string(placed) + ")");
      }
      const int remaining = spec_.appleCount - placed;
      int size = rng_.bernoulli(spec_.clusterProbability)
                     ? static_cast<int>(rng_.integer(spec_.clusterMin, spec_.clusterMax))
                     : 1;
      size = std::min(size, remaining);
      const Vector3d spur = spurPoint();
      const double r0 = rng_.uniform(spec_.radiusMin, spec_.radiusMax);
      const double stem = rng_.uniform(0.015, 0.03);
      Vector3d first = spur - Vector3d(rng_.uniform(0.0, 0.02), 0.0, stem + r0);
      if (overlapsApple(first, r0, 0.004) || hitsStructure(first, r0)) {
        continue;
      }
      const Pattern colour = pickColour();
      const int id = size > 1 ? cluster++ : -1;
      addApple(first, r0, colour, id);
      spurs_.push_back({spur, first + Vector3d(0, 0, r0 * 0.85), 0.0022});
      ++placed;
      Vector3d previous = first;
      double previousR = r0;
      for (int k = 1; k < size; ++k) {
        bool ok = false;
        for (int tries = 0; tries < 40 && !ok; ++tries) {
          const double r = rng_.uniform(spec_.radiusMin, spec_.radiusMax);
          const double angle = rng_.uniform(-std::numbers::pi, 0.25);  // mostly sideways and down
          const Vector3d dir = Vector3d(rng_.uniform(-0.35, 0.25), std::cos(angle), std::sin(angle)).normalized();
          // Touching: centre distance = sum of radii less a sliver, so the surfaces meet.
          const Vector3d c = previous + dir * (previousR + r - 0.0015);
          bool clash = false;
          for (const auto& a : scene_.apples) {
            if (&a != &scene_.apples.back() && (a.centre - c).norm() < a.radius + r - 0.002) {
              clash = true;
            }
          }
          if (!clash && !hitsStructure(c, r) && c.z() > spec_.bottomZ - 0.1) {
            const Pattern shade = rng_.bernoulli(0.75) ? colour : pickColour();
            addApple(c, r, shade, id);
            spurs_.push_back({spur, c + Vector3d(0, 0, r * 0.85), 0.0022});
            previous = c;
            previousR = r;
            ++placed;
            ok = true;
          }
        }
        if (!ok) {
          break;
        }
      }
    }
  }

  // ---- stems and spurs -------------------------------------------------------------------------
  void fruitingSpurs() {
    Material stem = makeMaterial(Pattern::Bark, {0.2F, 0.15F, 0.07F}, 0.1F);
    for (const Segment& s : spurs_) {
      const std::uint32_t o = addObject(ObjectClass::Branch, stem, "stem");
      capsule(o, s.a, s.b, s.radius);
      foliage_.push_back({s.a, s.b, s.radius});
    }
  }

  // ---- leaves ------------------------------------------------------------------------------------
  void leaves() {
    if (foliage_.empty() || spec_.leafCount == 0) {
      return;
    }
    leavesOnApples();
    for (int i = 0; i < spec_.leafCount; ++i) {
      for (int tries = 0; tries < 30; ++tries) {
        const Segment& b =
            foliage_[static_cast<std::size_t>(rng_.integer(0, static_cast<std::int64_t>(foliage_.size()) - 1))];
        const Vector3d anchor = b.a + rng_.uniform() * (b.b - b.a);
        const double length = rng_.uniform(spec_.leafLengthMin, spec_.leafLengthMax);
        const Vector3d offset(rng_.normal(0.0, spec_.leafSpread * 0.45), rng_.normal(0.0, spec_.leafSpread * 0.7),
                              rng_.normal(0.0, spec_.leafSpread * 0.6));
        const Vector3d centre = anchor + offset;
        if (overlapsApple(centre, 0.45 * length, 0.003)) {
          continue;
        }
        // Orientation: normals lean towards the camera side (-x) and the sky, with wide spread.
        Vector3d normal(-rng_.uniform(0.2, 1.0), rng_.normal(0.0, 0.6), rng_.uniform(-0.3, 1.0));
        normal.normalize();
        const Vector3d major = normal.cross(Vector3d(rng_.normal(), rng_.normal(), rng_.normal())).normalized();
        addLeaf(makeMaterial(Pattern::Leaf, leafColour(), 0.2F), centre, normal, major, length);
        break;
      }
    }
  }

  Vector3f leafColour() {
    // Leaf colours drawn in HSV: mostly dark green, some younger and lighter, some yellowing (towards the hue of
    // yellow-green apples), some dusty (spray residue, dust: paler and greyer).
    const double kind = rng_.uniform();
    if (kind < 0.15) {
      return hsv(rng_.normal(88.0, 8.0), rng_.uniform(0.55, 0.75), rng_.uniform(0.5, 0.65));  // young
    }
    if (kind < 0.25) {
      return hsv(rng_.normal(58.0, 8.0), rng_.uniform(0.6, 0.85), rng_.uniform(0.5, 0.7));  // yellowing
    }
    if (kind < 0.37) {
      return hsv(rng_.normal(95.0, 12.0), rng_.uniform(0.2, 0.4), rng_.uniform(0.45, 0.62));  // dusty
    }
    return hsv(rng_.normal(100.0, 8.0), rng_.uniform(0.55, 0.8), rng_.uniform(0.3, 0.5));
  }

  /// Leaves lying on apples: tangent to the skin on the camera side, a few millimetres off it.
  void leavesOnApples() {
    const std::size_t apples = scene_.apples.size();
    for (std::size_t i = 0; i < apples; ++i) {
      if (!rng_.bernoulli(spec_.leavesOnApples)) {
        continue;
      }
      const AppleTruth& apple = scene_.apples[i];
      Vector3d normal(-rng_.uniform(0.3, 1.0), rng_.normal(0.0, 0.6), rng_.normal(0.0, 0.6));
      normal.normalize();
      const double reach = apple.radii.maxCoeff() + rng_.uniform(0.001, 0.004);
      const Vector3d major = normal.cross(Vector3d(rng_.normal(), rng_.normal(), rng_.normal())).normalized();
      const double length = rng_.uniform(spec_.leafLengthMin, spec_.leafLengthMax);
      addLeaf(makeMaterial(Pattern::Leaf, leafColour(), 0.2F), apple.centre + reach * normal, normal, major, length);
    }
  }

  void addLeaf(const Material& leaf, const Vector3d& centre, const Vector3d& normal, const Vector3d& major,
               double length) {
    const Vector3d minor = normal.cross(major);
    const std::uint32_t o = addObject(ObjectClass::Leaf, leaf, "leaf");
    Shape s;
    s.kind = ShapeKind::EllipticDisc;
    s.a = centre.cast<float>();
    s.axes.col(0) = major.cast<float>();
    s.axes.col(1) = minor.cast<float>();
    s.axes.col(2) = normal.cast<float>();
    s.radii = Vector3f(static_cast<float>(length / 2),
                       static_cast<float>(length / 2 * rng_.uniform(spec_.leafAspectMin, spec_.leafAspectMax)), 0.F);
    s.object = o;
    scene_.shapes.push_back(s);
  }

  /// The printed board: a white rectangle with its squares (materials.cpp), its x axis along the columns (to the
  /// viewer's right), y along the rows (up for an upright board).
  void calibrationBoard(const BoardSpec& b) {
    Material paper = makeMaterial(Pattern::Chessboard, {0.80F, 0.80F, 0.78F}, 0.F);
    paper.chessboard = {b.squaresX, b.squaresY, static_cast<float>(b.square)};
    const std::uint32_t o = addObject(ObjectClass::Background, paper, "calibration board");
    const Vector3d normal = b.facing.normalized();
    Vector3d right = Vector3d::UnitZ().cross(normal);
    if (right.norm() < 1e-6) {
      right = Vector3d::UnitY();
    }
    right = Eigen::AngleAxisd(b.rollDeg * std::numbers::pi / 180.0, normal) * right.normalized();
    Shape s;
    s.kind = ShapeKind::Rectangle;
    s.a = b.centre.cast<float>();
    s.axes.col(0) = right.cast<float>();
    s.axes.col(1) = normal.cross(right).cast<float>();
    s.axes.col(2) = normal.cast<float>();
    s.radii = Vector3f(static_cast<float>(b.square * b.squaresX / 2 + b.margin),
                       static_cast<float>(b.square * b.squaresY / 2 + b.margin), 0.F);
    s.object = o;
    scene_.shapes.push_back(s);
  }

  void background() {
    Material ground = makeMaterial(Pattern::Ground, {0.16F, 0.13F, 0.08F}, 0.3F);
    const std::uint32_t g = addObject(ObjectClass::Background, ground, "ground");
    scene_.planes.push_back({Vector3f(0.F, 0.F, static_cast<float>(spec_.groundZ)), Vector3f::UnitZ(), g});
    Material wall = makeMaterial(Pattern::Wall, {0.2F, 0.24F, 0.2F}, 0.1F);
    const std::uint32_t w = addObject(ObjectClass::Background, wall, "next row");
    scene_.planes.push_back({Vector3f(static_cast<float>(spec_.wallX), 0.F, 0.F), -Vector3f::UnitX(), w});
  }

  const SceneSpec& spec_;
  core::Rng rng_;
  Scene scene_;
  std::vector<double> wireHeights_;
  std::vector<Planned> planned_;
  std::vector<Segment> obstacles_;  ///< posts, leaders, laterals: apples must not cut into them
  std::vector<Segment> foliage_;    ///< where leaves grow: upper leaders, laterals, stems
  std::vector<Segment> spurs_;
};

}  // namespace

Scene generateScene(const SceneSpec& spec, std::uint64_t seed) {
  return Builder(spec, seed).build();
}

}  // namespace pomeseg::sim
