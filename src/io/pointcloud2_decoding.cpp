/** @brief Field-generic PointCloud2 decoding into LidarScan. */
#include "pointcloud2_decoding.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ins_ndt_fdie {
namespace {

using sensor_msgs::PointField;

/** Reads one scalar of a PointField datatype as double (little-endian host assumed). */
double readScalar(const uint8_t* p, uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case PointField::UINT8: {
      uint8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case PointField::INT16: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case PointField::UINT16: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case PointField::INT32: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PointField::UINT32: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
  }
  return std::nan("");
}

size_t scalarSize(uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
    case PointField::UINT8:
      return 1;
    case PointField::INT16:
    case PointField::UINT16:
      return 2;
    case PointField::INT32:
    case PointField::UINT32:
    case PointField::FLOAT32:
      return 4;
    case PointField::FLOAT64:
      return 8;
  }
  return 0;
}

/** A ring field's value as a ring number; 0 when it is none (negative, too large or NaN). */
uint16_t ringNumber(double value) {
  return value >= 0.0 && value <= 65535.0 ? static_cast<uint16_t>(value) : 0;
}

struct FieldRef {
  const PointField* field = nullptr;
  explicit operator bool() const { return field != nullptr; }
  double read(const uint8_t* point) const {
    return readScalar(point + field->offset, field->datatype);
  }
};

FieldRef findField(const sensor_msgs::PointCloud2& cloud, const std::string& name,
                   uint32_t point_step) {
  for (const auto& f : cloud.fields) {
    if (f.name == name && scalarSize(f.datatype) > 0 &&
        static_cast<uint64_t>(f.offset) + scalarSize(f.datatype) <= point_step)
      return FieldRef{&f};
  }
  return FieldRef{};
}

}  // namespace

PointCloud2Decoding decodePointCloud2(const sensor_msgs::PointCloud2& cloud) {
  PointCloud2Decoding out;
  out.scan.t = cloud.header.stamp.toSec();
  out.scan.frame_id = cloud.header.frame_id;
  if (cloud.is_bigendian) {
    out.error = "big-endian PointCloud2 is not supported";
    return out;
  }
  const uint32_t step = cloud.point_step;
  const size_t count = static_cast<size_t>(cloud.width) * cloud.height;
  // 64-bit products: width, height, point_step and row_step are 32-bit each, so their
  // products overflow 32 bits on a corrupt header (and would pass a 32-bit check).
  const uint64_t row_bytes = static_cast<uint64_t>(cloud.width) * step;
  const uint64_t data_bytes = static_cast<uint64_t>(cloud.row_step) * cloud.height;
  if (step == 0 || cloud.row_step < row_bytes || cloud.data.size() < data_bytes) {
    out.error = "PointCloud2 data size does not match width/height/point_step";
    return out;
  }
  const FieldRef x = findField(cloud, "x", step), y = findField(cloud, "y", step),
                 z = findField(cloud, "z", step);
  if (!x || !y || !z) {
    out.error = "PointCloud2 has no x/y/z fields";
    return out;
  }
  const FieldRef intensity = findField(cloud, "intensity", step);
  const FieldRef ring = findField(cloud, "ring", step);
  FieldRef time = findField(cloud, "time", step);
  double time_scale = 1.0;
  if (!time) {
    time = findField(cloud, "t", step);
    time_scale = 1e-9;  // Ouster-style nanoseconds
  }
  out.has_time_field = static_cast<bool>(time);
  out.scan.has_point_time = out.has_time_field;
  // No points: a width of 0 with any height (up to 2^32 rows of nothing) passes the size check.
  if (count == 0) return out;
  out.scan.points.reserve(count);
  for (uint32_t row = 0; row < cloud.height; ++row) {
    const uint8_t* row_data = cloud.data.data() + static_cast<size_t>(row) * cloud.row_step;
    for (uint32_t col = 0; col < cloud.width; ++col) {
      const uint8_t* p = row_data + static_cast<size_t>(col) * step;
      LidarPoint pt;
      pt.x = static_cast<float>(x.read(p));
      pt.y = static_cast<float>(y.read(p));
      pt.z = static_cast<float>(z.read(p));
      pt.intensity = intensity ? static_cast<float>(intensity.read(p)) : 0.f;
      pt.ring = ring ? ringNumber(ring.read(p)) : 0;
      pt.time_offset_s = time ? static_cast<float>(time.read(p) * time_scale) : 0.f;
      if (!std::isfinite(pt.x) || !std::isfinite(pt.y) || !std::isfinite(pt.z) ||
          !std::isfinite(pt.time_offset_s)) {
        ++out.non_finite_points;
        continue;
      }
      out.scan.points.push_back(pt);
    }
  }
  return out;
}

}  // namespace ins_ndt_fdie
