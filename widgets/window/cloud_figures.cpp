#include "widgets/window/cloud_figures.h"

#include <QLocale>

namespace pomeseg::widgets {

QString formatCount(std::uint64_t n) {
  return QLocale().toString(static_cast<qulonglong>(n));
}

QString formatVector(const Eigen::Vector3f& v) {
  return QStringLiteral("%1, %2, %3").arg(v.x(), 0, 'f', 4).arg(v.y(), 0, 'f', 4).arg(v.z(), 0, 'f', 4);
}

}  // namespace pomeseg::widgets
