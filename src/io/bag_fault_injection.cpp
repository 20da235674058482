/** @brief injectBagFaults: a bag copy with sensor faults (see bag_fault_injection.h). */
#include "bag_fault_injection.h"

#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

/** Header stamps of the message types the readers use. */
template <class Message>
void shiftStamp(Message& m, double seconds) {
  m.header.stamp.fromSec(m.header.stamp.toSec() + seconds);
}

/** Applies `edit` to the typed message and writes it under the original connection. */
template <class Message, class Edit>
bool writeEdited(rosbag::Bag& out, const rosbag::MessageInstance& m, ros::Time time, Edit edit) {
  auto message = m.instantiate<Message>();
  if (!message) return false;
  edit(*message);
  out.write(m.getTopic(), time, *message, m.getConnectionHeader());
  return true;
}

/** Shifts the header stamp whatever the sensor type; false for other types. */
bool writeRestamped(rosbag::Bag& out, const rosbag::MessageInstance& m, double seconds) {
  auto shift = [seconds](auto& message) { shiftStamp(message, seconds); };
  return writeEdited<sensor_msgs::Imu>(out, m, m.getTime(), shift) ||
         writeEdited<sensor_msgs::NavSatFix>(out, m, m.getTime(), shift) ||
         writeEdited<sensor_msgs::PointCloud2>(out, m, m.getTime(), shift) ||
         writeEdited<geometry_msgs::TwistWithCovarianceStamped>(out, m, m.getTime(), shift);
}

/** x, y, z (float32 at the fields' offsets) of every point of a cloud, edited in place. */
template <class Edit>
void editPoints(sensor_msgs::PointCloud2& cloud, Edit edit) {
  uint32_t offsets[3] = {0, 4, 8};
  for (const auto& f : cloud.fields) {
    if (f.name == "x") offsets[0] = f.offset;
    if (f.name == "y") offsets[1] = f.offset;
    if (f.name == "z") offsets[2] = f.offset;
  }
  const size_t points = static_cast<size_t>(cloud.width) * cloud.height;
  for (size_t i = 0; i < points && (i + 1) * cloud.point_step <= cloud.data.size(); ++i) {
    uint8_t* p = cloud.data.data() + i * cloud.point_step;
    float xyz[3];
    for (int k = 0; k < 3; ++k) std::memcpy(&xyz[k], p + offsets[k], 4);
    edit(xyz);
    for (int k = 0; k < 3; ++k) std::memcpy(p + offsets[k], &xyz[k], 4);
  }
}

sensor_msgs::PointCloud2 overflowingCloud(ros::Time stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = stamp;
  cloud.header.frame_id = "velodyne";
  for (const char* name : {"x", "y", "z", "intensity"}) {
    sensor_msgs::PointField f;
    f.name = name, f.offset = 4 * static_cast<uint32_t>(cloud.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32, f.count = 1;
    cloud.fields.push_back(f);
  }
  cloud.width = (1u << 28) + 1, cloud.height = 1, cloud.point_step = 16, cloud.row_step = 16;
  cloud.data.assign(16, 0);
  return cloud;
}

}  // namespace

namespace {

/** Copies messages one by one, applying the first fault whose topic and window match. */
class FaultWriter {
 public:
  FaultWriter(rosbag::Bag& out, const std::vector<BagFault>& faults, double bag_begin_s,
              InjectionReport& report)
      : out_(out), faults_(faults), begin_s_(bag_begin_s), report_(report) {
    fired_.assign(faults.size(), false);
  }

  void copy(const rosbag::MessageInstance& m) {
    ++report_.messages_read;
    const double since_start_s = m.getTime().toSec() - begin_s_;
    for (size_t i = 0; i < faults_.size(); ++i) {
      const BagFault& f = faults_[i];
      if (f.kind == "truncate" || (!f.topic.empty() && f.topic != m.getTopic())) continue;
      const bool one_message = actsOnOneMessage(f.kind);
      const bool in_window =
          one_message ? !fired_[i] && since_start_s >= f.start_s
                      : since_start_s >= f.start_s && since_start_s < f.start_s + f.duration_s;
      if (!in_window) continue;
      fired_[i] = true;
      if (apply(f, i, m)) return;
    }
    if (held_ && held_->getTopic() == m.getTopic()) flushHeld();  // the window ended
    write(m, m.getTime());
  }

  void finish() { flushHeld(); }

 private:
  /** True when the fault took care of the message (written, dropped or held). */
  bool apply(const BagFault& f, size_t index, const rosbag::MessageInstance& m) {
    if (f.kind == "gnss_outage" || f.kind == "imu_gap" || f.kind == "lidar_dropout") {
      ++report_.messages_dropped;
      return true;
    }
    bool written = false;
    if (f.kind == "gnss_jump") {
      written = edit<sensor_msgs::NavSatFix>(m, [&f](auto& fix) {
        fix.latitude += f.magnitude / 111320.0;  // [m] north -> [deg], about the WGS84 metre
      });
    } else if (f.kind == "gnss_frozen") {
      written = edit<sensor_msgs::NavSatFix>(m, [this, index](auto& fix) {
        auto [frozen, inserted] = frozen_fix_.try_emplace(index, fix);
        fix.latitude = frozen->second.latitude, fix.longitude = frozen->second.longitude;
        fix.altitude = frozen->second.altitude;
      });
    } else if (f.kind == "imu_saturation") {
      written = edit<sensor_msgs::Imu>(m, [&f](auto& imu) {
        auto clip = [](double v, double limit) { return std::clamp(v, -limit, limit); };
        imu.linear_acceleration.x = clip(imu.linear_acceleration.x, f.magnitude);
        imu.linear_acceleration.y = clip(imu.linear_acceleration.y, f.magnitude);
        imu.linear_acceleration.z = clip(imu.linear_acceleration.z, f.magnitude);
        imu.angular_velocity.x = clip(imu.angular_velocity.x, 0.5);
        imu.angular_velocity.y = clip(imu.angular_velocity.y, 0.5);
        imu.angular_velocity.z = clip(imu.angular_velocity.z, 0.5);
      });
    } else if (f.kind == "lidar_half_blocked") {
      written = edit<sensor_msgs::PointCloud2>(m, [&f](auto& cloud) {
        editPoints(cloud, [&f](float* xyz) {
          if (xyz[1] > f.magnitude) {  // left of the car, beyond the truck's side
            const float scale = static_cast<float>(f.magnitude) / xyz[1];
            for (int k = 0; k < 3; ++k) xyz[k] *= scale;
          }
        });
      });
    } else if (f.kind == "scan_nan") {
      written = edit<sensor_msgs::PointCloud2>(m, [](auto& cloud) {
        editPoints(cloud, [](float* xyz) { xyz[0] = xyz[1] = xyz[2] = NAN; });
      });
    } else if (f.kind == "clock_jump" || f.kind == "stamp_outlier") {
      written = writeRestamped(out_, m, f.magnitude);
      if (written) ++report_.messages_written, ++report_.messages_changed;
      return written;
    } else if (f.kind == "duplicate") {
      write(m, m.getTime());
      write(m, m.getTime());
      ++report_.messages_changed;
      return true;
    } else if (f.kind == "reorder") {
      if (!held_) {
        held_.emplace(m);
        return true;
      }
      const ros::Time held_time = held_->getTime();
      write(m, held_time);  // the later message arrives first, at the earlier record time
      write(*held_, m.getTime());
      report_.messages_changed += 2;
      held_.reset();
      return true;
    } else if (f.kind == "wrong_type") {
      write(m, m.getTime());
      std_msgs::String text;
      text.data = "not a " + m.getDataType();
      out_.write(m.getTopic(), m.getTime(), text, m.getConnectionHeader());
      ++report_.messages_written, ++report_.messages_changed;
      return true;
    } else if (f.kind == "bad_cloud") {
      write(m, m.getTime());
      out_.write(m.getTopic(), m.getTime(), overflowingCloud(m.getTime()), m.getConnectionHeader());
      ++report_.messages_written, ++report_.messages_changed;
      return true;
    }
    if (written) ++report_.messages_written, ++report_.messages_changed;
    return written;
  }

  template <class Message, class Edit>
  bool edit(const rosbag::MessageInstance& m, Edit e) {
    return writeEdited<Message>(out_, m, m.getTime(), e);
  }

  void write(const rosbag::MessageInstance& m, ros::Time time) {
    out_.write(m.getTopic(), time, m, m.getConnectionHeader());
    ++report_.messages_written;
  }

  void flushHeld() {
    if (!held_) return;
    write(*held_, held_->getTime());
    held_.reset();
  }

  rosbag::Bag& out_;
  const std::vector<BagFault>& faults_;
  double begin_s_;
  InjectionReport& report_;
  std::vector<bool> fired_;
  std::map<size_t, sensor_msgs::NavSatFix> frozen_fix_;
  std::optional<rosbag::MessageInstance> held_;
};

}  // namespace

InjectionReport injectBagFaults(const std::string& in, const std::string& out,
                                const std::vector<BagFault>& faults) {
  InjectionReport report;
  {
    rosbag::Bag input, output;
    try {
      input.open(in, rosbag::bagmode::Read);
    } catch (const std::exception& e) {
      throw std::runtime_error(in + ": cannot read the bag: " + e.what());
    }
    output.open(out, rosbag::bagmode::Write);
    output.setCompression(rosbag::compression::LZ4);
    rosbag::View view(input);
    FaultWriter writer(output, faults, view.size() ? view.getBeginTime().toSec() : 0.0, report);
    for (const rosbag::MessageInstance& m : view) writer.copy(m);
    writer.finish();
  }
  for (const BagFault& f : faults) {
    if (f.kind != "truncate") continue;
    const auto size = std::filesystem::file_size(out);
    const auto kept = static_cast<uintmax_t>(std::clamp(f.magnitude, 0.0, 1.0) * size);
    std::filesystem::resize_file(out, kept);
    report.bytes_cut += size - kept;
  }
  return report;
}

}  // namespace ins_ndt_fdie
