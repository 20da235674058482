/** @brief Decodes MRPT Velodyne raw packets into a LidarScan with per-point time and ring. */
#pragma once

#include <ins_ndt_fdie/types.h>
#include <mrpt/obs/VelodyneCalibration.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mrpt::obs {
class CObservationVelodyneScan;
}

namespace ins_ndt_fdie {

struct VelodyneDecodeOptions {
  /** [m] MRPT's default; the observation's own minRange/maxRange also apply (the larger min). */
  float min_range_m = 1.0f;
  float max_range_m = 130.0f;  ///< [m]
  /** [s] points stamped later than this after the scan start have a corrupt packet time. */
  double max_sweep_duration_s = 1.0;
};

/** Points dropped by the decoder (returns without a distance are never points at all). */
struct VelodyneDecodeStats {
  size_t non_finite_points = 0;
  size_t late_points = 0;  ///< time offset outside [0, max_sweep_duration_s]
};

/**
 * A calibration that cannot decode the packets (none at all, an unsupported laser count, or a
 * laser count that contradicts the packets' model id). Every scan would fail or be wrong, so
 * this is a configuration error, not a skippable bad scan.
 */
class VelodyneCalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/**
 * A calibration from a model name known to MRPT ("VLP16", "HDL32", "HDL64") or from a
 * manufacturer XML (or MRPT YAML) file path. An empty string gives an empty calibration, which
 * decodeVelodyneScan() reads as "use the calibration embedded in each observation".
 * Throws VelodyneCalibrationError naming the model or path when it cannot be loaded.
 */
mrpt::obs::VelodyneCalibration loadVelodyneCalibration(const std::string& model_or_path);

/** ring[laser_id] = rank of the beam by elevation, lowest = 0 (as the ROS velodyne driver). */
std::vector<uint16_t> ringsByElevation(const mrpt::obs::VelodyneCalibration& calibration);

/**
 * Decodes one sweep with MRPT's generatePointCloud(). Points are in the sensor frame of MRPT
 * and of the ROS velodyne driver (x forward, y left, z up); `sensorPose` is not applied.
 * scan.t = the observation stamp (firing of the first laser of the first packet), each point's
 * time_offset_s = its firing time minus scan.t. MRPT stamps points per packet only; the firing
 * time inside the packet is recovered from the point's corrected azimuth and the packet's
 * rotation rate (exact for a steady rotation). An empty `calibration` uses the observation's
 * embedded one. Throws VelodyneCalibrationError (see above); MRPT errors propagate.
 */
LidarScan decodeVelodyneScan(const mrpt::obs::CObservationVelodyneScan& scan,
                             const mrpt::obs::VelodyneCalibration& calibration,
                             const VelodyneDecodeOptions& options = {},
                             VelodyneDecodeStats* stats = nullptr);

}  // namespace ins_ndt_fdie
