#include "engine/io/pcl_cloud_conversion.h"

#include <pcl/PCLPointCloud2.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

namespace pomeseg::io::detail {
namespace {

using pcl::PCLPointField;

std::optional<std::size_t> fieldIndex(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (std::size_t i = 0; i < blob.fields.size(); ++i) {
    if (blob.fields[i].name == name) {
      return i;
    }
  }
  return std::nullopt;
}

template <typename T>
double loadAs(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

/// Reads one value of any PCL datatype as double; nullopt for types this build does not know.
std::optional<double> loadValue(std::uint8_t datatype, const std::uint8_t* p) {
  switch (datatype) {
    case PCLPointField::INT8:
      return loadAs<std::int8_t>(p);
    case PCLPointField::UINT8:
      return loadAs<std::uint8_t>(p);
    case PCLPointField::INT16:
      return loadAs<std::int16_t>(p);
    case PCLPointField::UINT16:
      return loadAs<std::uint16_t>(p);
    case PCLPointField::INT32:
      return loadAs<std::int32_t>(p);
    case PCLPointField::UINT32:
      return loadAs<std::uint32_t>(p);
    case PCLPointField::FLOAT32:
      return loadAs<float>(p);
    case PCLPointField::FLOAT64:
      return loadAs<double>(p);
    default:
      return std::nullopt;
  }
}

std::size_t datatypeSize(std::uint8_t datatype) {
  switch (datatype) {
    case PCLPointField::INT8:
    case PCLPointField::UINT8:
      return 1;
    case PCLPointField::INT16:
    case PCLPointField::UINT16:
      return 2;
    case PCLPointField::INT32:
    case PCLPointField::UINT32:
    case PCLPointField::FLOAT32:
      return 4;
    case PCLPointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

}  // namespace

ConversionResult fromPcl(const pcl::PCLPointCloud2& blob, bool keepNonFinite) {
  ConversionResult result;
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.data.size() < n * blob.point_step) {
    throw std::runtime_error("point data is shorter than WIDTH x HEIGHT x point size");
  }
  const auto ix = fieldIndex(blob, "x");
  const auto iy = fieldIndex(blob, "y");
  const auto iz = fieldIndex(blob, "z");
  if (!ix || !iy || !iz) {
    throw std::runtime_error("the cloud has no x, y, z fields");
  }
  const PCLPointField* axes[3] = {&blob.fields[*ix], &blob.fields[*iy], &blob.fields[*iz]};
  for (const auto* axis : axes) {
    if (axis->datatype != PCLPointField::FLOAT32 && axis->datatype != PCLPointField::FLOAT64) {
      throw std::runtime_error("field '" + axis->name + "' is not floating point");
    }
  }
  auto colorIndex = fieldIndex(blob, "rgb");
  if (!colorIndex) {
    colorIndex = fieldIndex(blob, "rgba");
  }
  const PCLPointField* color = colorIndex ? &blob.fields[*colorIndex] : nullptr;
  if (color != nullptr && datatypeSize(color->datatype) != 4) {
    result.warnings.push_back("field '" + color->name + "' is not a packed 4-byte colour; colour ignored");
    color = nullptr;
  }

  std::vector<const PCLPointField*> scalars;
  for (const auto& f : blob.fields) {
    if (f.name == "x" || f.name == "y" || f.name == "z" || (color != nullptr && &f == color) || f.name == "_") {
      continue;
    }
    if (f.count != 1) {
      result.warnings.push_back("field '" + f.name + "' has " + std::to_string(f.count) +
                                " values per point; not loaded");
      continue;
    }
    if (datatypeSize(f.datatype) == 0) {
      result.warnings.push_back("field '" + f.name + "' has an unsupported data type; not loaded");
      continue;
    }
    scalars.push_back(&f);
  }

  core::PointCloud& cloud = result.cloud;
  cloud.points.reserve(n);
  if (color != nullptr) {
    cloud.colors.reserve(n);
  }
  for (const auto* f : scalars) {
    // Unsigned ids stay unsigned when written back; everything else is stored as float.
    const bool integer = f->datatype == PCLPointField::UINT8 || f->datatype == PCLPointField::UINT16 ||
                         f->datatype == PCLPointField::UINT32;
    cloud.fields.push_back(
        {f->name, {}, integer ? core::ScalarField::Storage::UInt32 : core::ScalarField::Storage::Float32});
    cloud.fields.back().values.reserve(n);
  }

  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* point = blob.data.data() + i * blob.point_step;
    Eigen::Vector3f p;
    for (int a = 0; a < 3; ++a) {
      p[a] = static_cast<float>(*loadValue(axes[a]->datatype, point + axes[a]->offset));
    }
    if (!core::isFinitePoint(p)) {
      ++result.nonFinite;
      if (!keepNonFinite) {
        continue;
      }
    }
    cloud.points.push_back(p);
    if (color != nullptr) {
      const std::uint8_t* c = point + color->offset;  // PCL packs colour as little-endian 0xAARRGGBB
      cloud.colors.push_back({c[2], c[1], c[0]});
    }
    for (std::size_t s = 0; s < scalars.size(); ++s) {
      cloud.fields[s].values.push_back(
          static_cast<float>(*loadValue(scalars[s]->datatype, point + scalars[s]->offset)));
    }
  }
  if (keepNonFinite || result.nonFinite == 0) {
    cloud.width = blob.width;
    cloud.height = blob.height;
  } else {
    cloud.width = static_cast<std::uint32_t>(cloud.points.size());
    cloud.height = 1;
    result.warnings.push_back("dropped " + std::to_string(result.nonFinite) +
                              " points with NaN or infinite coordinates");
  }
  if (cloud.points.empty()) {
    cloud.width = 0;
    cloud.height = 1;
  }
  return result;
}

void toPcl(const core::PointCloud& cloud, pcl::PCLPointCloud2& blob) {
  blob = pcl::PCLPointCloud2{};
  const bool organized = static_cast<std::size_t>(cloud.width) * cloud.height == cloud.size() && cloud.height > 1;
  blob.width = organized ? cloud.width : static_cast<std::uint32_t>(cloud.size());
  blob.height = organized ? cloud.height : 1;
  blob.is_bigendian = false;
  blob.is_dense = false;

  std::uint32_t offset = 0;
  const auto addField = [&](const std::string& name, std::uint8_t datatype) {
    PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = datatype;
    f.count = 1;
    blob.fields.push_back(f);
    offset += 4;
  };
  addField("x", PCLPointField::FLOAT32);
  addField("y", PCLPointField::FLOAT32);
  addField("z", PCLPointField::FLOAT32);
  if (cloud.hasColors()) {
    addField("rgb", PCLPointField::FLOAT32);
  }
  for (const auto& f : cloud.fields) {
    addField(f.name, f.storage == core::ScalarField::Storage::UInt32 ? PCLPointField::UINT32 : PCLPointField::FLOAT32);
  }
  blob.point_step = offset;
  blob.row_step = blob.point_step * blob.width;
  blob.data.resize(static_cast<std::size_t>(blob.point_step) * cloud.size());

  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::uint8_t* out = blob.data.data() + i * blob.point_step;
    std::memcpy(out, cloud.points[i].data(), 12);
    std::uint32_t next = 12;
    if (cloud.hasColors()) {
      const auto& c = cloud.colors[i];
      const std::uint8_t packed[4] = {c.b, c.g, c.r, 255};
      std::memcpy(out + next, packed, 4);
      next += 4;
    }
    for (const auto& f : cloud.fields) {
      if (f.storage == core::ScalarField::Storage::UInt32) {
        const float v = f.values[i];
        const auto u = std::isfinite(v) && v > 0.0F ? static_cast<std::uint32_t>(std::lround(v)) : std::uint32_t{0};
        std::memcpy(out + next, &u, 4);
      } else {
        std::memcpy(out + next, &f.values[i], 4);
      }
      next += 4;
    }
  }
}

}  // namespace pomeseg::io::detail
