/** @brief Test helper: a ROS message serialized and deserialized, as a subscriber in another
 * process gets it. */
#pragma once

#include <ros/serialization.h>

#include <cstdint>
#include <vector>

namespace ins_ndt_fdie::test {

template <class M>
M overTheWire(const M& m) {
  const uint32_t size = ros::serialization::serializationLength(m);
  std::vector<uint8_t> buffer(size);
  ros::serialization::OStream out(buffer.data(), size);
  ros::serialization::serialize(out, m);
  M back;
  ros::serialization::IStream in(buffer.data(), size);
  ros::serialization::deserialize(in, back);
  return back;
}

}  // namespace ins_ndt_fdie::test
