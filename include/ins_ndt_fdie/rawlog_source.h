/** @brief Reads IMU, GNSS and Velodyne observations from an MRPT rawlog file. */
#pragma once

#include <ins_ndt_fdie/sensor_source.h>

#include <memory>
#include <string>

namespace ins_ndt_fdie {

struct RawlogSourceOptions {
  /** Velodyne calibration: a model name known to MRPT ("VLP16", "HDL32") or an XML file path. */
  std::string velodyne_calibration = "VLP16";
  double reorder_window_s = 0.5;                                        ///< [s]
  double max_stamp_jump_s = TimeOrderingBuffer::kDefaultMaxStampJumpS;  ///< [s]
};

/**
 * Observations of an MRPT rawlog (either format: observations only, or action/sensory-frame
 * pairs), in stamp order. CObservationIMU -> ImuSample (body FLU), CObservationGPS -> GnssFix
 * (from GGA, ellipsoidal height) and GnssVelocity (from RMC when present),
 * CObservationVelodyneScan -> LidarScan decoded with the calibration (ring sorted by beam
 * elevation as the ROS Velodyne driver does, per-point time from the scan start).
 * The stream name is the observation's sensorLabel (GNSS velocities: "<sensorLabel>/velocity",
 * since a fix and its velocity share one stamp). Other observation types are skipped and
 * counted. Throws std::runtime_error on a missing or unreadable file.
 */
class RawlogSource : public SensorSource {
 public:
  explicit RawlogSource(const std::string& path, const RawlogSourceOptions& options = {});
  ~RawlogSource() override;

  std::optional<SensorMessage> next() override;
  std::pair<Time, Time> timeSpan() const override;
  const InputStats& stats() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ins_ndt_fdie
