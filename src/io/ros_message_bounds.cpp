/** @brief Length checks on serialized ROS messages (see ros_message_bounds.h). */
#include "ros_message_bounds.h"

#include <cstring>

namespace ins_ndt_fdie {
namespace {

/** Reads the serialized layout front to back; any read past the end marks it broken. */
class LayoutCursor {
 public:
  LayoutCursor(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool ok() const { return ok_; }
  void skip(size_t bytes) {
    if (!ok_ || bytes > size_ - position_) {
      ok_ = false;
      return;
    }
    position_ += bytes;
  }
  uint32_t u32() {
    uint32_t v = 0;
    if (ok_ && size_ - position_ >= 4) std::memcpy(&v, data_ + position_, 4);
    skip(4);
    return ok_ ? v : 0;
  }
  /** A length-prefixed string or byte vector. */
  void bytes() { skip(u32()); }
  void header() {
    skip(12);  // seq, stamp.sec, stamp.nsec
    bytes();   // frame_id
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t position_ = 0;
  bool ok_ = true;
};

}  // namespace

bool headerLengthFits(const uint8_t* data, size_t size) {
  LayoutCursor c(data, size);
  c.header();
  return c.ok();
}

bool pointCloud2LengthsFit(const uint8_t* data, size_t size) {
  LayoutCursor c(data, size);
  c.header();
  c.skip(8);  // height, width
  const uint32_t fields = c.u32();
  for (uint32_t i = 0; i < fields && c.ok(); ++i) {
    c.bytes();  // name
    c.skip(9);  // offset (u32), datatype (u8), count (u32)
  }
  c.skip(9);  // is_bigendian (u8), point_step, row_step
  c.bytes();  // data
  c.skip(1);  // is_dense
  return c.ok();
}

}  // namespace ins_ndt_fdie
