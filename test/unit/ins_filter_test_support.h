/** @brief Shared fixtures of the INS/GNSS filter tests: datum, generic state, simulated drives. */
#pragma once

#include <gnss_generator.h>
#include <imu_generator.h>
#include <ins_gnss_core.h>
#include <ins_ndt_fdie/earth_model.h>
#include <kinematic_trajectory.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace ins_ndt_fdie::ins_test {

using ins::InsState;
using ins::kDegToRad;

/** The datum of every simulated drive of the filter tests. */
inline const Geodetic kDatum{37.7210, -122.4723, 31.6};

/** A generic nominal state away from every singular or trivial configuration. */
InsState genericState();

/** Filter params of the default (tactical) grade. */
ins::InsGnssParams tacticalParams();

/** IMU samples and GNSS epochs delivered in time order (GNSS first on equal stamps). */
void feedInOrder(ins::InsGnssCore& core, const std::vector<ImuSample>& imu,
                 const std::vector<sim::GnssEpoch>& gnss, bool with_velocity,
                 const std::function<void(const ImuSample&)>& after_imu = nullptr);

/** The IMU and GNSS of one simulated drive. */
struct SimulatedDrive {
  std::vector<ImuSample> imu;
  std::vector<sim::GnssEpoch> gnss;
};

/** A drive along `loop` with the default (tactical) simulated IMU and a GNSS of the template. */
SimulatedDrive simulateLoop(double duration_s, uint64_t seed, double gnss_rate_hz,
                            const sim::GnssGeneratorParams& gnss_template,
                            const sim::SplineTrajectory& loop);

/** Open-sky GNSS: 1 m horizontal, 2 m vertical, 0.05 m/s, reported as they are. */
sim::GnssGeneratorParams nominalGnss();

}  // namespace ins_ndt_fdie::ins_test
