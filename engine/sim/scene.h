/// @brief Scene: the simulated orchard as value types (shapes, objects with class and instance id, apples).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pomeseg::sim {

/// Ground-truth class of every object in a scene.
enum class ObjectClass : std::uint8_t { Background = 0, Apple = 1, Leaf = 2, Branch = 3, Wire = 4, Post = 5 };
[[nodiscard]] const char* className(ObjectClass cls);

/// How an object's surface is coloured (see materials.h).
enum class Pattern : std::uint8_t {
  RedApple,
  BicolourApple,
  GreenApple,
  Leaf,
  Bark,
  Metal,
  Wood,
  Ground,
  Wall,
  Chessboard
};

/// A printed chessboard (Pattern::Chessboard) in a Rectangle's own frame: `squaresX` × `squaresY` squares of
/// `square` metres centred on the shape, the square at local (−x, −y) black, a white margin around them.
struct ChessboardPrint {
  int squaresX = 0;
  int squaresY = 0;
  float square = 0.F;
};

struct Material {
  Pattern pattern = Pattern::Wall;
  Eigen::Vector3f base{0.5F, 0.5F, 0.5F};         ///< linear albedo, 0..1
  Eigen::Vector3f blushDirection{0.F, 0.F, 1.F};  ///< bicolour apples: the sun-facing side
  float variation = 0.1F;                         ///< per-object random tint already folded into base; texture strength
  std::uint32_t textureSeed = 0;
  Eigen::Vector3f blush{0.62F, 0.07F, 0.05F};  ///< bicolour apples: the blush's linear albedo
  float blushCoverage = 0.5F;                  ///< bicolour apples: share of the skin the blush covers (0..1)
  float russet = 0.F;                          ///< apples: share of the skin covered by brown russet (0..1)
  ChessboardPrint chessboard;                  ///< Pattern::Chessboard only
};

[[nodiscard]] inline Material makeMaterial(Pattern pattern, const Eigen::Vector3f& base, float variation = 0.1F) {
  Material m;
  m.pattern = pattern;
  m.base = base;
  m.variation = variation;
  return m;
}

/// One object of the scene: everything with the same instance id (an apple, a leaf, a branch).
struct SceneObject {
  std::uint16_t instanceId = 0;  ///< 1..65535; 0 means "no object" in label images
  ObjectClass cls = ObjectClass::Background;
  Material material;
  std::string name;  ///< e.g. "apple 3", "post left"
};

enum class ShapeKind : std::uint8_t { Ellipsoid, Capsule, EllipticDisc, Rectangle };

/// A ray-castable shape (floats: the tracer's precision is far below sensor noise).
/// - Ellipsoid: centre `a`, semi-axes `radii` along the columns of `axes`.
/// - Capsule: segment `a`..`b`, `radius`.
/// - EllipticDisc (a leaf): centre `a`, unit normal `axes.col(2)`, semi-axes `radii.x()` along
///   `axes.col(0)` and `radii.y()` along `axes.col(1)`.
/// - Rectangle (a calibration board): as EllipticDisc, with half extents `radii.x()` and `radii.y()`.
struct Shape {
  ShapeKind kind = ShapeKind::Ellipsoid;
  Eigen::Vector3f a = Eigen::Vector3f::Zero();
  Eigen::Vector3f b = Eigen::Vector3f::Zero();
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();
  Eigen::Vector3f radii = Eigen::Vector3f::Ones();
  float radius = 0.F;
  std::uint32_t object = 0;  ///< index into Scene::objects
};

/// An infinite plane (ground, far wall): not in the BVH, tested for every ray.
struct Plane {
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  std::uint32_t object = 0;
};

/// Ground truth of one apple.
struct AppleTruth {
  std::uint16_t instanceId = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;  ///< mean of the semi-axes
  Eigen::Vector3d radii = Eigen::Vector3d::Zero();
  std::uint32_t shape = 0;  ///< index into Scene::shapes
  int cluster = -1;         ///< apples touching each other share a cluster id (-1: single)
};

/// A complete scene in the robot base frame (metres, z up).
/// Threading: a plain value; share as const.
struct Scene {
  std::string name;
  std::uint64_t seed = 0;
  std::vector<SceneObject> objects;
  std::vector<Shape> shapes;
  std::vector<Plane> planes;
  std::vector<AppleTruth> apples;
  Eigen::Vector3f skyColor{0.62F, 0.72F, 0.85F};     ///< colour where a ray hits nothing
  Eigen::Vector3f sunDirection{-0.4F, 0.3F, 0.86F};  ///< towards the sun (unit after normalisation)

  [[nodiscard]] const SceneObject* objectByInstance(std::uint16_t id) const;
  /// Number of objects of a class.
  [[nodiscard]] std::size_t count(ObjectClass cls) const;
};

/// Axis-aligned bounds of one shape.
void shapeBounds(const Shape& shape, Eigen::Vector3f& lo, Eigen::Vector3f& hi);

}  // namespace pomeseg::sim
