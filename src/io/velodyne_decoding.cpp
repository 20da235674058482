/** @brief Velodyne raw packets -> LidarScan: MRPT geometry, per-firing time, ROS ring order. */
#include "velodyne_decoding.h"

#include <mrpt/core/Clock.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/system/datetime.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>

namespace ins_ndt_fdie {
namespace {

using Velodyne = mrpt::obs::CObservationVelodyneScan;

// Firing timing of the Velodyne manuals, as MRPT uses it to correct azimuths [us].
constexpr double kVlp16FiringUs = 55.296;  // a block holds two firings of the 16 lasers
constexpr double kVlp16LaserUs = 2.304;    // between two lasers of one firing
constexpr double kHdl32FiringUs = 46.08;   // a block holds one firing of the 32 lasers
constexpr double kHdl32LaserUs = 1.152;
constexpr uint32_t kHourUs = 3600u * 1000000u;  // the packets' GPS clock wraps every hour

// MRPT's packet accessors bind references to members of packed structs, which are misaligned
// inside a vector of 1206-byte packets (undefined behaviour): these read the bytes instead.
static_assert(sizeof(Velodyne::TVelodyneRawPacket) == 1206, "VLP-16/HDL-32 data packet layout");
static_assert(sizeof(Velodyne::raw_block_t) == 100, "header, rotation, 32 returns of 3 bytes");

/** The packet's GPS time [us after the top of the hour], little-endian at byte 1200. */
uint32_t gpsTimestampUs(const Velodyne::TVelodyneRawPacket& packet) {
  uint32_t us = 0;
  std::memcpy(&us, reinterpret_cast<const uint8_t*>(&packet) + sizeof(packet.blocks), sizeof(us));
  return us;
}

/** A block's azimuth [0.01 deg], little-endian at byte 2 of the block. */
uint16_t blockRotation(const Velodyne::raw_block_t& block) {
  uint16_t rotation = 0;
  std::memcpy(&rotation, reinterpret_cast<const uint8_t*>(&block) + 2, sizeof(rotation));
  return rotation;
}

/** Laser count implied by the packets' model id byte, or 0 when the id is unknown / absent. */
size_t laserCountOfModel(uint8_t model_id) {
  switch (model_id) {
    case 0x21:
      return 32;  // HDL-32E
    case 0x22:
      return 16;  // VLP-16, Puck LITE
    case 0x24:
      return 16;  // Puck Hi-Res
    case 0x28:
      return 32;  // VLP-32C
    default:
      return 0;
  }
}

void checkCalibrationFitsPackets(const mrpt::obs::VelodyneCalibration& calibration,
                                 const Velodyne& scan) {
  const size_t lasers = calibration.laser_corrections.size();
  if (lasers == 0) {
    throw VelodyneCalibrationError("Velodyne scan '" + scan.sensorLabel +
                                   "': no calibration (none configured, none embedded)");
  }
  if (lasers != 16 && lasers != 32 && lasers != 64) {
    throw VelodyneCalibrationError("Velodyne scan '" + scan.sensorLabel + "': calibration has " +
                                   std::to_string(lasers) + " lasers; MRPT decodes 16, 32 or 64");
  }
  for (const auto& packet : scan.scan_packets) {
    const size_t expected = laserCountOfModel(packet.velodyne_model_ID);
    if (expected != 0 && expected != lasers) {
      throw VelodyneCalibrationError(
          "Velodyne scan '" + scan.sensorLabel + "': calibration has " + std::to_string(lasers) +
          " lasers but the packets come from a " + std::to_string(expected) + "-laser model (id " +
          std::to_string(packet.velodyne_model_ID) + ")");
    }
  }
}

/** What is needed to turn MRPT's per-packet stamp into a per-firing time. */
struct PacketTiming {
  mrpt::system::TTimeStamp mrpt_stamp;  ///< the stamp MRPT gives every point of the packet
  double offset_us = 0.0;               ///< packet start after the scan start
  double first_rotation = 0.0;          ///< [0.01 deg] azimuth of block 0
  double rotation_per_us = 0.0;         ///< [0.01 deg/us] 0: unknown, no intra-packet time
  double duration_us = 0.0;
  double firing_us = 0.0;  ///< firing period; 0: no firing model (HDL-64)
  double laser_us = 0.0;   ///< delay between consecutive lasers of one firing
};

/** Median azimuth step between firing blocks, as MRPT computes it [0.01 deg]. */
int medianRotationStep(const Velodyne::TVelodyneRawPacket& packet, int blocks_per_step) {
  std::vector<int> steps;
  for (int i = 0; i + blocks_per_step < Velodyne::BLOCKS_PER_PACKET; ++i) {
    const int step_start = blockRotation(packet.blocks[i]);
    const int step_end = blockRotation(packet.blocks[i + blocks_per_step]);
    steps.push_back((Velodyne::ROTATION_MAX_UNITS + step_end - step_start) %
                    Velodyne::ROTATION_MAX_UNITS);
  }
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return steps[steps.size() / 2];
}

std::vector<PacketTiming> packetTimings(const Velodyne& scan, size_t lasers) {
  std::vector<PacketTiming> timings;
  if (scan.scan_packets.empty()) return timings;
  const uint32_t first_us = gpsTimestampUs(scan.scan_packets.front());
  for (const auto& packet : scan.scan_packets) {
    const uint32_t this_us = gpsTimestampUs(packet);
    // Same arithmetic as MRPT, so that mrpt_stamp equals the stamp MRPT hands to add_point().
    const uint32_t elapsed_us =
        this_us >= first_us ? this_us - first_us : kHourUs + this_us - first_us;
    PacketTiming timing;
    timing.mrpt_stamp = mrpt::system::timestampAdd(scan.timestamp, elapsed_us * 1e-6);
    timing.offset_us = elapsed_us;
    timing.first_rotation = blockRotation(packet.blocks[0]);
    const bool dual = packet.laser_return_mode == Velodyne::RETMODE_DUAL;
    const int blocks_per_step = dual ? 2 : 1;  // dual return: two blocks per azimuth
    // HDL-64: MRPT has no firing model, its points keep the packet stamp.
    timing.firing_us = lasers == 16 ? kVlp16FiringUs : lasers == 32 ? kHdl32FiringUs : 0.0;
    timing.laser_us = lasers == 16 ? kVlp16LaserUs : lasers == 32 ? kHdl32LaserUs : 0.0;
    const double block_us = lasers == 16 ? 2.0 * kVlp16FiringUs : timing.firing_us;
    if (block_us > 0.0) {
      timing.rotation_per_us = medianRotationStep(packet, blocks_per_step) / block_us;
      timing.duration_us = block_us * Velodyne::BLOCKS_PER_PACKET / blocks_per_step;
    }
    timings.push_back(timing);
  }
  return timings;
}

/** Receives MRPT's points and stores them as LidarPoints with ring and time offset. */
class PointCollector : public Velodyne::PointCloudStorageWrapper {
 public:
  PointCollector(std::vector<PacketTiming> timings, std::vector<uint16_t> rings,
                 const VelodyneDecodeOptions& options, LidarScan* out, VelodyneDecodeStats* stats)
      : timings_(std::move(timings)),
        rings_(std::move(rings)),
        options_(options),
        out_(out),
        stats_(stats) {}

  void reserve(std::size_t n) override { out_->points.reserve(n); }

  void add_point(float x, float y, float z, uint8_t intensity,
                 const mrpt::system::TTimeStamp& packet_stamp, const float azimuth,
                 uint16_t laser_id) override {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      ++stats_->non_finite_points;
      return;
    }
    const double offset_s = firingOffsetUs(packet_stamp, azimuth, laser_id) * 1e-6;
    if (!(offset_s >= 0.0 && offset_s <= options_.max_sweep_duration_s)) {
      ++stats_->late_points;
      return;
    }
    LidarPoint point;
    point.x = x;
    point.y = y;
    point.z = z;
    point.intensity = intensity;
    point.ring = laser_id < rings_.size() ? rings_[laser_id] : laser_id;
    point.time_offset_s = static_cast<float>(offset_s);
    out_->points.push_back(point);
  }

 private:
  /**
   * Firing time after the scan start: packet offset + time inside the packet. The azimuth
   * travelled since block 0 estimates the latter within ~1.5 us (MRPT rounds azimuths to
   * 0.01 deg), far less than half a firing period, so it snaps to the exact firing schedule.
   */
  double firingOffsetUs(const mrpt::system::TTimeStamp& packet_stamp, float azimuth,
                        uint16_t laser_id) {
    const PacketTiming* packet = findPacket(packet_stamp);
    if (packet == nullptr) {  // not expected; fall back to MRPT's per-packet stamp
      return std::chrono::duration<double, std::micro>(packet_stamp - timings_.front().mrpt_stamp)
          .count();
    }
    if (packet->rotation_per_us <= 0.0) return packet->offset_us;
    const double travelled =
        std::fmod(azimuth - packet->first_rotation + 2.0 * Velodyne::ROTATION_MAX_UNITS,
                  Velodyne::ROTATION_MAX_UNITS);
    const double estimate_us = travelled / packet->rotation_per_us;
    const double laser_delay_us = laser_id * packet->laser_us;
    const double firing = std::round((estimate_us - laser_delay_us) / packet->firing_us);
    const double inside_us = std::max(0.0, firing) * packet->firing_us + laser_delay_us;
    return packet->offset_us + std::min(inside_us, packet->duration_us);
  }

  /** MRPT visits packets in order, so the search starts at the last packet found. */
  const PacketTiming* findPacket(const mrpt::system::TTimeStamp& stamp) {
    for (size_t tried = 0; tried < timings_.size(); ++tried) {
      const size_t index = (cursor_ + tried) % timings_.size();
      if (timings_[index].mrpt_stamp == stamp) {
        cursor_ = index;
        return &timings_[index];
      }
    }
    return nullptr;
  }

  std::vector<PacketTiming> timings_;
  std::vector<uint16_t> rings_;
  VelodyneDecodeOptions options_;
  LidarScan* out_;
  VelodyneDecodeStats* stats_;
  size_t cursor_ = 0;
};

bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

mrpt::obs::VelodyneCalibration loadVelodyneCalibration(const std::string& model_or_path) {
  mrpt::obs::VelodyneCalibration calibration;
  if (model_or_path.empty()) return calibration;
  const bool looks_like_path = model_or_path.find('/') != std::string::npos ||
                               endsWith(model_or_path, ".xml") || endsWith(model_or_path, ".yaml");
  if (fileExists(model_or_path)) {
    const bool yaml = endsWith(model_or_path, ".yaml") || endsWith(model_or_path, ".yml");
    const bool loaded = yaml ? calibration.loadFromYAMLFile(model_or_path)
                             : calibration.loadFromXMLFile(model_or_path);
    if (!loaded || calibration.empty()) {
      throw VelodyneCalibrationError("cannot parse Velodyne calibration file '" + model_or_path +
                                     "'");
    }
    return calibration;
  }
  if (looks_like_path) {
    throw VelodyneCalibrationError("Velodyne calibration file not found: '" + model_or_path + "'");
  }
  calibration = mrpt::obs::VelodyneCalibration::LoadDefaultCalibration(model_or_path);
  if (calibration.empty()) {
    throw VelodyneCalibrationError("unknown Velodyne model '" + model_or_path +
                                   "' (MRPT knows VLP16, HDL32, HDL64; or give a calibration "
                                   "XML/YAML file path)");
  }
  return calibration;
}

std::vector<uint16_t> ringsByElevation(const mrpt::obs::VelodyneCalibration& calibration) {
  const auto& lasers = calibration.laser_corrections;
  std::vector<size_t> by_elevation(lasers.size());
  std::iota(by_elevation.begin(), by_elevation.end(), 0);
  std::stable_sort(by_elevation.begin(), by_elevation.end(), [&](size_t a, size_t b) {
    return lasers[a].verticalCorrection < lasers[b].verticalCorrection;
  });
  std::vector<uint16_t> ring_of_laser(lasers.size());
  for (size_t rank = 0; rank < by_elevation.size(); ++rank) {
    ring_of_laser[by_elevation[rank]] = static_cast<uint16_t>(rank);
  }
  return ring_of_laser;
}

LidarScan decodeVelodyneScan(const mrpt::obs::CObservationVelodyneScan& scan,
                             const mrpt::obs::VelodyneCalibration& calibration,
                             const VelodyneDecodeOptions& options, VelodyneDecodeStats* stats) {
  const mrpt::obs::VelodyneCalibration& used = calibration.empty() ? scan.calibration : calibration;
  checkCalibrationFitsPackets(used, scan);

  LidarScan out;
  out.t = mrpt::Clock::toDouble(scan.timestamp);
  out.frame_id = scan.sensorLabel;
  out.has_point_time = true;
  if (scan.scan_packets.empty()) return out;

  // generatePointCloud() is non-const and reads the member calibration: decode a copy holding
  // only the raw data, so the caller's observation stays untouched.
  Velodyne work;
  work.timestamp = scan.timestamp;
  work.sensorLabel = scan.sensorLabel;
  work.minRange = scan.minRange;
  work.maxRange = scan.maxRange;
  work.scan_packets = scan.scan_packets;
  work.calibration = used;

  VelodyneDecodeStats local_stats;
  PointCollector collector(packetTimings(work, used.laser_corrections.size()),
                           ringsByElevation(used), options, &out,
                           stats != nullptr ? stats : &local_stats);
  Velodyne::TGeneratePointCloudParameters params;
  params.minDistance = options.min_range_m;
  params.maxDistance = options.max_range_m;
  // The storage-wrapper overload always hands over the packet stamp and the laser id.
  work.generatePointCloud(collector, params);
  return out;
}

}  // namespace ins_ndt_fdie
