/**
 * @brief Fuzzes Velodyne packet decoding: the bytes are raw VLP-16/HDL-32 data packets
 * (1206 bytes each, at most 80) plus the observation's range limits, decoded with the VLP16
 * calibration as the rawlog reader does. MRPT's own decoding errors are std::exceptions the
 * reader counts as undecodable scans.
 */
#include <mrpt/obs/CObservationVelodyneScan.h>

#include <cstring>

#include "velodyne_decoding.h"
#include "fuzz_target.h"

INS_NDT_FDIE_FUZZ_TARGET(velodyne) {
  using Packet = mrpt::obs::CObservationVelodyneScan::TVelodyneRawPacket;
  static const mrpt::obs::VelodyneCalibration calibration =
      ins_ndt_fdie::loadVelodyneCalibration("VLP16");
  constexpr size_t kHeaderBytes = 2;  // min and max range in metres
  constexpr size_t kMaxPackets = 80;
  if (size < kHeaderBytes) return 0;
  mrpt::obs::CObservationVelodyneScan scan;
  scan.minRange = data[0] / 10.0;
  scan.maxRange = data[1] * 2.0;
  const size_t packets = std::min((size - kHeaderBytes) / sizeof(Packet), kMaxPackets);
  scan.scan_packets.resize(packets);
  if (packets > 0)
    std::memcpy(scan.scan_packets.data(), data + kHeaderBytes, packets * sizeof(Packet));
  ins_ndt_fdie::VelodyneDecodeStats stats;
  try {
    const ins_ndt_fdie::LidarScan decoded =
        ins_ndt_fdie::decodeVelodyneScan(scan, calibration, {}, &stats);
    for (const auto& p : decoded.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.time_offset_s)) __builtin_trap();
  } catch (const std::exception&) {
    // VelodyneCalibrationError (model id against the calibration) or MRPT's errors: counted
  }
  return 0;
}
