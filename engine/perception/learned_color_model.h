/// @brief LearnedColorModel: fruit-versus-background colour classifier learned from labelled pixels (OpenCV EM
/// Gaussian mixtures of CIE a*b* chroma), read from and written to a small model file.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/progress.h"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::perception {

/// Labelled colours to learn from: fruit skin, and everything else (leaves, wood, sky, soil, wires).
/// Threading: a plain value.
struct ColorSamples {
  std::vector<core::Rgb8> fruit;
  std::vector<core::Rgb8> background;
  std::vector<std::string> sources;  ///< where they came from (files), for the model's record

  void merge(const ColorSamples& other);
};

/// The feature the mixtures are fitted in: CIE a*b* chroma (lightness, which follows exposure and shade, left out —
/// the default), or all of L*a*b*.
enum class ColorSpace { Lab, Ab };
[[nodiscard]] const char* colorSpaceName(ColorSpace space);

struct ColorModelTrainOptions {
  ColorSpace space = ColorSpace::Ab;
  int fruitComponents = 4;       ///< Gaussians of the fruit mixture (skin, blush, shade, highlight)
  int backgroundComponents = 8;  ///< Gaussians of the background mixture (sunlit / shaded leaves, wood, sky, soil)
  std::size_t maxSamplesPerClass = 10000;  ///< a random subset of each class is fitted (EM time grows linearly: ~1.5 s)
  double threshold = 0.0;  ///< keep when log p(c | fruit) − log p(c | background) > threshold (0: equal priors)
  std::uint64_t seed = 1;  ///< subsampling and EM initialisation
};

/// What a model was trained on, kept in its file.
struct ColorModelRecord {
  std::size_t fruitSamples = 0;       ///< labelled fruit colours available
  std::size_t backgroundSamples = 0;  ///< labelled background colours available
  std::vector<std::string> sources;
  std::string created;  ///< ISO-8601 UTC
};

/// A trained classifier. keeps() is a table look-up (64 levels per RGB channel, built when the model is trained or
/// read), so filtering a million points takes milliseconds. Threading: immutable after construction; copies share
/// the trained mixtures and the table, and every const member may be called from any thread.
class LearnedColorModel {
 public:
  /// Fits both mixtures. Throws core::InputError when a class has fewer than 50 samples or EM fails;
  /// core::Cancelled on a stop request.
  [[nodiscard]] static LearnedColorModel train(const ColorSamples& samples, const ColorModelTrainOptions& options,
                                               const core::Progress& progress = {}, const std::stop_token& stop = {});
  /// Reads a model file (OpenCV FileStorage: YAML, XML or JSON). Throws core::InputError naming the file and what is
  /// wrong (missing, not a FileStorage document, not a pomeseg colour model, a newer version, untrained or
  /// non-finite mixtures).
  [[nodiscard]] static LearnedColorModel read(const std::filesystem::path& path);
  /// Writes the model atomically (the format follows the extension: .yml / .yaml, .xml, .json).
  void write(const std::filesystem::path& path) const;

  /// log p(c | fruit) − log p(c | background) for one colour (table value).
  [[nodiscard]] float logRatio(const core::Rgb8& color) const;
  [[nodiscard]] bool keeps(const core::Rgb8& color) const { return logRatio(color) > threshold_; }
  /// The same ratio evaluated by the mixtures themselves (OpenCV EM::predict2) at this exact colour: slow, for
  /// checking the table.
  [[nodiscard]] double exactLogRatio(const core::Rgb8& color) const;

  [[nodiscard]] double threshold() const { return threshold_; }
  /// The same model with another decision threshold (the table is shared).
  [[nodiscard]] LearnedColorModel withThreshold(double threshold) const;
  [[nodiscard]] ColorSpace space() const;
  [[nodiscard]] int fruitComponents() const;
  [[nodiscard]] int backgroundComponents() const;
  [[nodiscard]] const ColorModelRecord& record() const;

  /// The file format's name and version.
  static constexpr const char* kFormat = "pomeseg-color-model";
  static constexpr int kVersion = 1;

 private:
  struct Trained;
  explicit LearnedColorModel(std::shared_ptr<const Trained> trained, double threshold);
  std::shared_ptr<const Trained> trained_;
  double threshold_ = 0.0;
};

}  // namespace pomeseg::perception
