#include "engine/perception/learned_color_model.h"

#include "engine/core/error.h"
#include "engine/core/utc_time.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_file.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace pomeseg::perception {

namespace {

constexpr int kLevels = 64;           ///< table levels per RGB channel
constexpr int kStep = 256 / kLevels;  ///< 8-bit values per level
constexpr std::size_t kMinSamples = 50;
constexpr std::uintmax_t kMaxModelFileBytes = 16U << 20U;

int dimensions(ColorSpace space) {
  return space == ColorSpace::Lab ? 3 : 2;
}

/// Features of `colors` (one row each, CV_64F): L*a*b* (L 0–100, a and b about ±100), or a*b*.
cv::Mat features(const std::vector<core::Rgb8>& colors, ColorSpace space) {
  cv::Mat rgb(static_cast<int>(colors.size()), 1, CV_32FC3);
  for (std::size_t i = 0; i < colors.size(); ++i) {
    rgb.at<cv::Vec3f>(static_cast<int>(i)) = cv::Vec3f(colors[i].r / 255.F, colors[i].g / 255.F, colors[i].b / 255.F);
  }
  cv::Mat lab;
  cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);
  cv::Mat flat = lab.reshape(1, static_cast<int>(colors.size()));
  if (space == ColorSpace::Ab) {
    flat = flat.colRange(1, 3);
  }
  cv::Mat out;
  flat.convertTo(out, CV_64F);
  return out;
}

std::vector<core::Rgb8> subsample(const std::vector<core::Rgb8>& all, std::size_t most, std::mt19937_64& rng) {
  if (all.size() <= most) {
    return all;
  }
  std::vector<std::size_t> order(all.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<core::Rgb8> out;
  out.reserve(most);
  for (std::size_t i = 0; i < most; ++i) {
    out.push_back(all[order[i]]);
  }
  return out;
}

cv::Ptr<cv::ml::EM> fitMixture(const cv::Mat& samples, int components, const std::string& what) {
  cv::Ptr<cv::ml::EM> em = cv::ml::EM::create();
  em->setClustersNumber(components);
  em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_GENERIC);
  em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-4));
  bool ok = false;
  try {
    ok = em->trainEM(samples);
  } catch (const cv::Exception& e) {
    throw core::InputError(what, std::string("the Gaussian mixture could not be fitted: ") + e.what());
  }
  if (!ok) {
    throw core::InputError(what, "the Gaussian mixture could not be fitted (EM did not converge)");
  }
  return em;
}

bool finiteMixture(const cv::Ptr<cv::ml::EM>& em, int dims) {
  if (em.empty() || !em->isTrained()) {
    return false;
  }
  const cv::Mat means = em->getMeans();
  const cv::Mat weights = em->getWeights();
  if (means.cols != dims || means.rows != em->getClustersNumber() ||
      weights.total() != static_cast<std::size_t>(means.rows)) {
    return false;
  }
  return cv::checkRange(means) && cv::checkRange(weights);
}

/// A fitted mixture's parameters, for evaluating its log density at many points quickly (EM::predict2 allocates per
/// call; the table needs 2 × 64³ evaluations). Same value as EM::predict2's first element (checked by a test).
class Mixture {
 public:
  explicit Mixture(const cv::ml::EM& em) {
    const cv::Mat means = em.getMeans();
    const cv::Mat weights = em.getWeights();
    std::vector<cv::Mat> covs;
    em.getCovs(covs);
    dims_ = means.cols;
    for (int k = 0; k < means.rows; ++k) {
      Component c;
      means.row(k).convertTo(c.mean, CV_64F);
      cv::Mat cov;
      covs[static_cast<std::size_t>(k)].convertTo(cov, CV_64F);
      c.inverse = cov.inv(cv::DECOMP_SVD);
      const double det = std::max(cv::determinant(cov), 1e-300);
      c.logNorm = std::log(std::max(weights.at<double>(k), 1e-300)) -
                  0.5 * (dims_ * std::log(2.0 * 3.14159265358979323846) + std::log(det));
      components_.push_back(std::move(c));
    }
  }
  [[nodiscard]] double logDensity(const double* x) const {
    double best = -std::numeric_limits<double>::infinity();
    std::vector<double> terms;
    terms.reserve(components_.size());
    for (const auto& c : components_) {
      double q = 0.0;
      for (int a = 0; a < dims_; ++a) {
        const double da = x[a] - c.mean.at<double>(a);
        for (int b = 0; b < dims_; ++b) {
          q += da * c.inverse.at<double>(a, b) * (x[b] - c.mean.at<double>(b));
        }
      }
      terms.push_back(c.logNorm - 0.5 * q);
      best = std::max(best, terms.back());
    }
    double sum = 0.0;
    for (const double t : terms) {
      sum += std::exp(t - best);
    }
    return best + std::log(sum);
  }

 private:
  struct Component {
    cv::Mat mean;
    cv::Mat inverse;
    double logNorm = 0.0;
  };
  int dims_ = 0;
  std::vector<Component> components_;
};

}  // namespace

void ColorSamples::merge(const ColorSamples& other) {
  fruit.insert(fruit.end(), other.fruit.begin(), other.fruit.end());
  background.insert(background.end(), other.background.begin(), other.background.end());
  sources.insert(sources.end(), other.sources.begin(), other.sources.end());
}

const char* colorSpaceName(ColorSpace space) {
  return space == ColorSpace::Lab ? "lab" : "ab";
}

struct LearnedColorModel::Trained {
  ColorSpace space = ColorSpace::Lab;
  cv::Ptr<cv::ml::EM> fruit;
  cv::Ptr<cv::ml::EM> background;
  ColorModelRecord record;
  std::vector<float> table;  ///< kLevels³ log ratios, index (r · kLevels + g) · kLevels + b

  /// Evaluates both mixtures at the centre of every table cell (one batch colour conversion).
  void buildTable() {
    std::vector<core::Rgb8> centres;
    centres.reserve(static_cast<std::size_t>(kLevels) * kLevels * kLevels);
    for (int r = 0; r < kLevels; ++r) {
      for (int g = 0; g < kLevels; ++g) {
        for (int b = 0; b < kLevels; ++b) {
          const auto centre = [](int level) { return static_cast<std::uint8_t>(level * kStep + kStep / 2); };
          centres.push_back({centre(r), centre(g), centre(b)});
        }
      }
    }
    const cv::Mat f = features(centres, space);
    const Mixture fruitMixture(*fruit);
    const Mixture backgroundMixture(*background);
    table.resize(centres.size());
    for (int i = 0; i < f.rows; ++i) {
      const double* x = f.ptr<double>(i);
      table[static_cast<std::size_t>(i)] =
          static_cast<float>(std::clamp(fruitMixture.logDensity(x) - backgroundMixture.logDensity(x), -1e6, 1e6));
    }
  }
};

LearnedColorModel::LearnedColorModel(std::shared_ptr<const Trained> trained, double threshold)
    : trained_(std::move(trained)), threshold_(threshold) {}

LearnedColorModel LearnedColorModel::train(const ColorSamples& samples, const ColorModelTrainOptions& options,
                                           const core::Progress& progress, const std::stop_token& stop) {
  const auto tooFew = [](const char* what, std::size_t n) {
    return core::InputError("colour model training", std::to_string(n) + " " + what + " colour sample(s); at least " +
                                                         std::to_string(kMinSamples) + " are needed");
  };
  if (samples.fruit.size() < kMinSamples) {
    throw tooFew("fruit", samples.fruit.size());
  }
  if (samples.background.size() < kMinSamples) {
    throw tooFew("background", samples.background.size());
  }
  if (options.fruitComponents < 1 || options.backgroundComponents < 1 || options.fruitComponents > 32 ||
      options.backgroundComponents > 32) {
    throw core::InputError("colour model training", "mixture components must be within 1–32");
  }
  std::mt19937_64 rng(options.seed);
  cv::theRNG().state = options.seed == 0 ? 1 : options.seed;  // EM's k-means initialisation
  auto trained = std::make_shared<Trained>();
  trained->space = options.space;
  trained->record.fruitSamples = samples.fruit.size();
  trained->record.backgroundSamples = samples.background.size();
  trained->record.sources = samples.sources;
  trained->record.created = core::utcTimestamp();

  progress.report(0.0, "fitting the fruit mixture");
  const cv::Mat fruit = features(subsample(samples.fruit, options.maxSamplesPerClass, rng), options.space);
  trained->fruit = fitMixture(fruit, std::min<int>(options.fruitComponents, fruit.rows / 10), "fruit colours");
  core::throwIfStopRequested(stop);
  progress.report(0.35, "fitting the background mixture");
  const cv::Mat background = features(subsample(samples.background, options.maxSamplesPerClass, rng), options.space);
  trained->background =
      fitMixture(background, std::min<int>(options.backgroundComponents, background.rows / 10), "background colours");
  core::throwIfStopRequested(stop);
  progress.report(0.75, "building the look-up table");
  trained->buildTable();
  progress.report(1.0);
  return LearnedColorModel(std::move(trained), options.threshold);
}

void LearnedColorModel::write(const std::filesystem::path& path) const {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  const char* memoryName = ext == ".xml" ? ".xml" : (ext == ".json" ? ".json" : ".yml");
  cv::FileStorage fs(memoryName, cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "format" << kFormat;
  fs << "version" << kVersion;
  fs << "color_space" << colorSpaceName(trained_->space);
  fs << "threshold" << threshold_;
  fs << "created" << trained_->record.created;
  fs << "fruit_samples" << static_cast<double>(trained_->record.fruitSamples);
  fs << "background_samples" << static_cast<double>(trained_->record.backgroundSamples);
  fs << "sources"
     << "[";
  for (const auto& s : trained_->record.sources) {
    fs << s;
  }
  fs << "]";
  fs << "fruit"
     << "{";
  trained_->fruit->write(fs);
  fs << "}";
  fs << "background"
     << "{";
  trained_->background->write(fs);
  fs << "}";
  io::writeTextFile(path, fs.releaseAndGetString());
}

LearnedColorModel LearnedColorModel::read(const std::filesystem::path& path) {
  const std::string source = path.string();
  const std::string text = io::readTextFile(path, kMaxModelFileBytes);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw core::InputError(source, "the colour model file is empty");
  }
  auto trained = std::make_shared<Trained>();
  double threshold = 0.0;
  try {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    if (!fs.isOpened()) {
      throw core::InputError(source, "not a colour model (not a YAML, XML or JSON FileStorage document)");
    }
    if (fs["format"].isNone() || static_cast<std::string>(fs["format"]) != kFormat) {
      throw core::InputError(source, std::string("not a colour model (no 'format: ") + kFormat + "')");
    }
    const int version = static_cast<int>(fs["version"]);
    if (version < 1 || version > kVersion) {
      throw core::InputError(source, "colour model version " + std::to_string(version) + " (this pomeseg reads 1 to " +
                                         std::to_string(kVersion) + ")");
    }
    const std::string space = fs["color_space"].isString() ? static_cast<std::string>(fs["color_space"]) : "";
    if (space != "lab" && space != "ab") {
      throw core::InputError(source, "color_space must be 'lab' or 'ab'");
    }
    trained->space = space == "lab" ? ColorSpace::Lab : ColorSpace::Ab;
    if (!fs["threshold"].isReal() && !fs["threshold"].isInt()) {
      throw core::InputError(source, "threshold must be a number");
    }
    threshold = static_cast<double>(fs["threshold"]);
    if (!std::isfinite(threshold)) {
      throw core::InputError(source, "threshold must be finite");
    }
    trained->record.created = fs["created"].isString() ? static_cast<std::string>(fs["created"]) : "";
    trained->record.fruitSamples = static_cast<std::size_t>(std::max(0.0, static_cast<double>(fs["fruit_samples"])));
    trained->record.backgroundSamples =
        static_cast<std::size_t>(std::max(0.0, static_cast<double>(fs["background_samples"])));
    for (const auto& s : fs["sources"]) {
      if (s.isString()) {
        trained->record.sources.push_back(static_cast<std::string>(s));
      }
    }
    for (const auto& [name, em] :
         {std::pair{"fruit", &trained->fruit}, std::pair{"background", &trained->background}}) {
      const cv::FileNode node = fs[name];
      if (!node.isMap()) {
        throw core::InputError(source, std::string("no '") + name + "' mixture");
      }
      *em = cv::ml::EM::create();
      (*em)->read(node);
      if (!finiteMixture(*em, dimensions(trained->space))) {
        throw core::InputError(source, std::string("the '") + name + "' mixture is incomplete or not finite");
      }
    }
  } catch (const cv::Exception& e) {
    throw core::InputError(source, std::string("not a readable colour model: ") + e.err);
  }
  trained->buildTable();
  return LearnedColorModel(std::move(trained), threshold);
}

float LearnedColorModel::logRatio(const core::Rgb8& c) const {
  const std::size_t i =
      (static_cast<std::size_t>(c.r / kStep) * kLevels + static_cast<std::size_t>(c.g / kStep)) * kLevels +
      static_cast<std::size_t>(c.b / kStep);
  return trained_->table[i];
}

double LearnedColorModel::exactLogRatio(const core::Rgb8& color) const {
  const cv::Mat f = features({color}, trained_->space);
  return trained_->fruit->predict2(f.row(0), cv::noArray())[0] -
         trained_->background->predict2(f.row(0), cv::noArray())[0];
}

LearnedColorModel LearnedColorModel::withThreshold(double threshold) const {
  return LearnedColorModel(trained_, threshold);
}
ColorSpace LearnedColorModel::space() const {
  return trained_->space;
}
int LearnedColorModel::fruitComponents() const {
  return trained_->fruit->getClustersNumber();
}
int LearnedColorModel::backgroundComponents() const {
  return trained_->background->getClustersNumber();
}
const ColorModelRecord& LearnedColorModel::record() const {
  return trained_->record;
}

}  // namespace pomeseg::perception
