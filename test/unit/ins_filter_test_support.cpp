/** @brief Shared fixtures of the INS/GNSS filter tests (definitions). */
#include "ins_filter_test_support.h"

namespace ins_ndt_fdie::ins_test {

InsState genericState() {
  InsState s;
  s.t = 100.0;
  s.latitude_rad = 37.0 * kDegToRad;
  s.longitude_rad = -122.0 * kDegToRad;
  s.height_m = 45.0;
  s.velocity_ned_mps = Eigen::Vector3d(10.0, -3.0, 0.2);
  s.q_ned_from_frd =
      ins::quaternionFromEulerNed(3.0 * kDegToRad, -2.0 * kDegToRad, 40.0 * kDegToRad);
  s.imu_errors.accel_bias_frd_mps2 = Eigen::Vector3d(0.01, -0.02, 0.005);
  s.imu_errors.gyro_bias_frd_radps = Eigen::Vector3d(1e-4, -2e-4, 5e-5);
  s.imu_errors.accel_scale = Eigen::Vector3d(1e-4, -2e-4, 3e-4);
  s.imu_errors.gyro_scale = Eigen::Vector3d(-1e-4, 2e-4, 1e-4);
  s.vehicle_speed_scale = 0.01;
  s.q_mounting_correction = ins::quaternionFromRotationVector(Eigen::Vector3d(0.0, 0.02, -0.03));
  return s;
}

ins::InsGnssParams tacticalParams() {
  ins::InsGnssParams params;
  params.imu_grade = "tactical";
  return params;
}

void feedInOrder(ins::InsGnssCore& core, const std::vector<ImuSample>& imu,
                 const std::vector<sim::GnssEpoch>& gnss, bool with_velocity,
                 const std::function<void(const ImuSample&)>& after_imu) {
  size_t g = 0;
  for (const ImuSample& sample : imu) {
    while (g < gnss.size() && gnss[g].fix.t <= sample.t) {
      core.processGnssFix(gnss[g].fix);
      if (with_velocity) core.processGnssVelocity(gnss[g].velocity);
      ++g;
    }
    core.processImu(sample);
    if (after_imu) after_imu(sample);
  }
}

SimulatedDrive simulateLoop(double duration_s, uint64_t seed, double gnss_rate_hz,
                            const sim::GnssGeneratorParams& gnss_template,
                            const sim::SplineTrajectory& loop) {
  sim::ImuGeneratorParams imu_params;
  imu_params.seed = seed;
  sim::ImuGenerator imu(kDatum, imu_params);
  sim::GnssGeneratorParams gnss_params = gnss_template;
  gnss_params.rate_hz = gnss_rate_hz;
  gnss_params.seed = seed + 1000;
  sim::GnssGenerator gnss(kDatum, gnss_params);
  SimulatedDrive drive;
  drive.imu = imu.generate(loop, 0.0, duration_s);
  drive.gnss = gnss.generate(loop, 0.0, duration_s);
  return drive;
}

sim::GnssGeneratorParams nominalGnss() {
  sim::GnssGeneratorParams p;
  p.white_sigma_horizontal_m = 1.0;
  p.white_sigma_vertical_m = 2.0;
  p.reported_sigma_horizontal_m = 1.0;
  p.reported_sigma_vertical_m = 2.0;
  p.velocity_white_sigma_mps = 0.05;
  p.reported_velocity_sigma_mps = 0.05;
  return p;
}

}  // namespace ins_ndt_fdie::ins_test
