/** @brief Benchmark: NEES consistency of the INS/GNSS filter over seeded simulated drives. */
#include <chi2.h>
#include <ins_ndt_fdie/earth_model.h>
#include <ins_gnss_core.h>
#include <gnss_generator.h>
#include <imu_generator.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace ins_ndt_fdie;

/** NEES of the position, velocity and attitude blocks at each evaluation epoch of one drive. */
struct DriveNees {
  std::vector<Eigen::Vector3d> nees;  // [position, velocity, attitude]
};

double blockNees(const ins::ErrorVector& e, const ins::CovarianceMatrix& p, int first) {
  const Eigen::Vector3d x = e.segment<3>(first);
  return x.dot(p.block<3, 3>(first, first).ldlt().solve(x));
}

/** One drive: the simulator's IMU has `sim_errors`, the filter is tuned for `grade`. */
DriveNees runDrive(uint64_t seed, const std::string& grade, const ins::ImuGrade& sim_errors,
                   double duration_s, const std::string& process) {
  const Geodetic datum{37.721, -122.4723, 31.6};
  // 90 s per lap at 10 m/s; enough laps to cover the drive.
  const int laps = static_cast<int>(std::ceil(duration_s / 90.0)) + 1;
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, laps);
  sim::ImuGeneratorParams imu_params;
  imu_params.seed = seed;
  imu_params.errors = sim_errors;
  sim::ImuGenerator imu_generator(datum, imu_params);
  sim::GnssGeneratorParams gnss_params;
  gnss_params.rate_hz = 1.0;
  gnss_params.white_sigma_horizontal_m = gnss_params.reported_sigma_horizontal_m = 1.0;
  gnss_params.white_sigma_vertical_m = gnss_params.reported_sigma_vertical_m = 2.0;
  gnss_params.velocity_white_sigma_mps = gnss_params.reported_velocity_sigma_mps = 0.05;
  gnss_params.seed = seed + 1000;
  sim::GnssGenerator gnss_generator(datum, gnss_params);
  const std::vector<ImuSample> imu = imu_generator.generate(loop, 0.0, duration_s);
  const std::vector<sim::GnssEpoch> gnss = gnss_generator.generate(loop, 0.0, duration_s);

  ins::InsGnssParams params;
  params.imu_grade = grade;
  params.sensor_error_process = process;
  params.use_nhc = std::getenv("USE_NHC") != nullptr;  // default off: no side-slip in the sim
  ins::InsGnssCore core(params);
  core.setDatum(datum);
  // Start from the truth perturbed by the initial sigmas (one draw per seed).
  std::mt19937_64 rng(seed + 7);
  std::normal_distribution<double> normal;
  NavState start = loop.at(0.0).navState();
  start.position_enu_m +=
      params.initial_position_sigma_m * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  start.velocity_enu_mps +=
      params.initial_velocity_sigma_mps * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  const Eigen::Vector3d tilt(params.initial_roll_pitch_sigma_deg * normal(rng),
                             params.initial_roll_pitch_sigma_deg * normal(rng),
                             params.initial_heading_sigma_deg * normal(rng));
  start.attitude = ins::quaternionFromRotationVector(tilt * ins::kDegToRad) * start.attitude;
  core.initializeFromReference(start);

  const ins::MapFrame map(datum);
  DriveNees out;
  size_t g = 0;
  for (const ImuSample& sample : imu) {
    while (g < gnss.size() && gnss[g].fix.t <= sample.t) {
      core.processGnssFix(gnss[g].fix);
      core.processGnssVelocity(gnss[g].velocity);
      ++g;
    }
    core.processImu(sample);
    const long tick = std::lround(sample.t * 100.0);
    if (tick % 100 != 50) continue;  // evaluate at 1 Hz, between GNSS epochs
    const ins::InsState truth = map.fromNavState(loop.at(sample.t).navState(), ins::InsState{});
    const ins::ErrorVector e = ins::errorStateBetween(core.insState(), truth);
    out.nees.push_back({blockNees(e, core.covariance(), ins::StateIndex::kPosition),
                        blockNees(e, core.covariance(), ins::StateIndex::kVelocity),
                        blockNees(e, core.covariance(), ins::StateIndex::kAttitude)});
  }
  return out;
}

/** The run-averaged NEES of `runs` drives against its 95 % bounds, as a Markdown table. */
void reportNees(const std::vector<DriveNees>& drives, const std::string& title) {
  const int runs = static_cast<int>(drives.size());
  const size_t epochs = drives.front().nees.size();
  // Average NEES over runs at each epoch; two-sided 95% bounds of chi2(3 runs) / runs.
  const double lower = ins::chi2Quantile(0.025, 3 * runs) / runs;
  const double upper = ins::chi2Quantile(0.975, 3 * runs) / runs;
  Eigen::Vector3d time_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d inside = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < epochs; ++k) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const DriveNees& d : drives) mean += d.nees[k] / runs;
    time_mean += mean / epochs;
    for (int i = 0; i < 3; ++i)
      inside(i) += (mean(i) >= lower && mean(i) <= upper) ? 1.0 / epochs : 0.0;
  }
  std::printf("%s, %zu epochs; 95%% bounds of the run-averaged NEES (3 dof): [%.3f, %.3f]\n",
              title.c_str(), epochs, lower, upper);
  std::printf(
      "| block | time-mean of run-averaged NEES | share of epochs inside the bounds "
      "|\n|---|---|---|\n");
  const char* names[3] = {"position", "velocity", "attitude"};
  for (int i = 0; i < 3; ++i)
    std::printf("| %s | %.3f | %.1f %% |\n", names[i], time_mean(i), 100.0 * inside(i));
}

/** The grade's figures with the in-run errors (white noise, bias instability) scaled. */
ins::ImuGrade scaledInRunErrors(ins::ImuGrade grade, double factor) {
  grade.accel_random_walk_mps_per_sqrt_h *= factor;
  grade.gyro_random_walk_deg_per_sqrt_h *= factor;
  grade.accel_bias_instability_mg *= factor;
  grade.gyro_bias_instability_degph *= factor;
  return grade;
}

}  // namespace

/**
 * Usage: ins_consistency [RUNS [GRADE [DURATION_S [PROCESS [MISMATCH]]]]]. The matched case
 * simulates the IMU the filter is tuned for; the mismatched case simulates one whose white
 * noise and bias instability are MISMATCH (default 2) times the tuning's (0: matched only).
 */
int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 20;
  const std::string grade = argc > 2 ? argv[2] : "tactical";
  const double duration_s = argc > 3 ? std::atof(argv[3]) : 300.0;
  const std::string process = argc > 4 ? argv[4] : "gauss_markov";
  const double mismatch = argc > 5 ? std::atof(argv[5]) : 2.0;
  ins::ImuGrade tuned;
  if (runs < 1 || !ins::imuGradeByName(grade, tuned)) {
    std::fprintf(stderr, "ins_consistency: need RUNS >= 1 and GRADE tactical or consumer\n");
    return 2;
  }
  char title[200];
  std::vector<DriveNees> drives;
  for (int r = 0; r < runs; ++r)
    drives.push_back(runDrive(100 + r, grade, tuned, duration_s, process));
  std::snprintf(title, sizeof(title), "grade %s (%s), %d drives x %.0f s", grade.c_str(),
                process.c_str(), runs, duration_s);
  reportNees(drives, title);
  if (mismatch <= 0.0) return 0;
  drives.clear();
  const ins::ImuGrade simulated = scaledInRunErrors(tuned, mismatch);
  for (int r = 0; r < runs; ++r)
    drives.push_back(runDrive(100 + r, grade, simulated, duration_s, process));
  std::snprintf(title, sizeof(title),
                "\nmismatched: filter tuned for %s, simulated IMU with %.3g x its white noise and "
                "bias instability (%s), %d drives x %.0f s",
                grade.c_str(), mismatch, process.c_str(), runs, duration_s);
  reportNees(drives, title);
  return 0;
}
