#include "tests/support/image_compare.h"

#include "tests/support/test_paths.h"

#include <QDir>
#include <QFileInfo>
#include <QSet>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace pomeseg::test {

ImageDifference compareImages(const QImage& actualIn, const QImage& expectedIn, int channelTolerance) {
  ImageDifference diff;
  const QImage actual = actualIn.convertToFormat(QImage::Format_RGB32);
  const QImage expected = expectedIn.convertToFormat(QImage::Format_RGB32);
  if (actual.size() != expected.size() || actual.isNull()) {
    return diff;
  }
  diff.sizeMismatch = false;
  diff.maxChannelDifference = 0;
  long long different = 0;
  for (int y = 0; y < actual.height(); ++y) {
    const auto* a = reinterpret_cast<const QRgb*>(actual.constScanLine(y));
    const auto* e = reinterpret_cast<const QRgb*>(expected.constScanLine(y));
    for (int x = 0; x < actual.width(); ++x) {
      const int d = std::max({std::abs(qRed(a[x]) - qRed(e[x])), std::abs(qGreen(a[x]) - qGreen(e[x])),
                              std::abs(qBlue(a[x]) - qBlue(e[x]))});
      diff.maxChannelDifference = std::max(diff.maxChannelDifference, d);
      if (d > channelTolerance) {
        ++different;
      }
    }
  }
  diff.fractionDifferent = static_cast<double>(different) / (static_cast<double>(actual.width()) * actual.height());
  return diff;
}

bool colorNear(const QColor& actual, const QColor& expected, int tolerance) {
  return std::abs(actual.red() - expected.red()) <= tolerance &&
         std::abs(actual.green() - expected.green()) <= tolerance &&
         std::abs(actual.blue() - expected.blue()) <= tolerance;
}

int pixelsNear(const QImage& image, const QColor& expected, int tolerance) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      n += colorNear(image.pixelColor(x, y), expected, tolerance) ? 1 : 0;
    }
  }
  return n;
}

std::string saveForInspection(const QImage& image, const std::string& name) {
  const auto path = failureArtifacts() / (name + ".png");
  image.save(QString::fromStdString(path.string()));
  return path.string();
}

std::string checkAgainstBaseline(const QImage& actual, const std::string& baselineDir, const std::string& name,
                                 int channelTolerance, double maxFractionDifferent) {
  const auto baselinePath = testsSource() / baselineDir / (name + ".png");
  const QString baselineFile = QString::fromStdString(baselinePath.string());
  if (qEnvironmentVariableIntValue("POMESEG_UPDATE_BASELINES") == 1) {
    QDir().mkpath(QFileInfo(baselineFile).absolutePath());
    actual.save(baselineFile);
    return {};
  }
  const QImage expected(baselineFile);
  if (expected.isNull()) {
    return "no baseline " + baselinePath.string() + "; actual saved as " + saveForInspection(actual, name + "-actual") +
           " (rerun with POMESEG_UPDATE_BASELINES=1 to accept it)";
  }
  const ImageDifference diff = compareImages(actual, expected, channelTolerance);
  if (!diff.sizeMismatch && diff.fractionDifferent <= maxFractionDifferent) {
    return {};
  }
  QImage difference(actual.size(), QImage::Format_RGB32);
  difference.fill(Qt::black);
  if (!diff.sizeMismatch) {
    const QImage a = actual.convertToFormat(QImage::Format_RGB32);
    const QImage e = expected.convertToFormat(QImage::Format_RGB32);
    for (int y = 0; y < a.height(); ++y) {
      for (int x = 0; x < a.width(); ++x) {
        const QRgb pa = a.pixel(x, y);
        const QRgb pe = e.pixel(x, y);
        const int d = std::max(
            {std::abs(qRed(pa) - qRed(pe)), std::abs(qGreen(pa) - qGreen(pe)), std::abs(qBlue(pa) - qBlue(pe))});
        difference.setPixel(x, y, d > channelTolerance ? qRgb(255, 0, 255) : qRgb(d * 4, d * 4, d * 4));
      }
    }
  }
  const std::string actualPath = saveForInspection(actual, name + "-actual");
  const std::string diffPath = saveForInspection(difference, name + "-diff");
  return "image differs from " + baselinePath.string() + ": " +
         (diff.sizeMismatch ? std::string("size mismatch")
                            : std::to_string(diff.fractionDifferent * 100.0) + "% of pixels beyond tolerance " +
                                  std::to_string(channelTolerance)) +
         "; actual: " + actualPath + ", difference: " + diffPath;
}

double foregroundFraction(const QImage& imageIn, const QColor& background, int tolerance) {
  const QImage image = imageIn.convertToFormat(QImage::Format_RGB32);
  long long count = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (!colorNear(QColor(image.pixel(x, y)), background, tolerance)) {
        ++count;
      }
    }
  }
  return static_cast<double>(count) / (static_cast<double>(image.width()) * image.height());
}

int distinctColours(const QImage& image) {
  QSet<QRgb> colours;
  for (int y = 0; y < image.height(); y += 2) {
    for (int x = 0; x < image.width(); x += 2) {
      colours.insert(image.pixel(x, y) & 0xF0F0F0U);
    }
  }
  return static_cast<int>(colours.size());
}

int scalarBarPixels(const QImage& image, core::ScalarPalette palette) {
  int count = 0;
  for (int y = image.height() * 12 / 100; y < image.height() * 88 / 100; ++y) {
    for (int x = image.width() * 80 / 100; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      for (double t = 0.0; t <= 1.0; t += 0.05) {
        const core::Rgb8 p = core::scalarColor(palette, t);
        if (std::abs(c.red() - p.r) < 20 && std::abs(c.green() - p.g) < 20 && std::abs(c.blue() - p.b) < 20) {
          ++count;
          break;
        }
      }
    }
  }
  return count;
}

}  // namespace pomeseg::test
