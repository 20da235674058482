/** @brief Benchmark: IMU samples per second of the INS/GNSS core incl. covariance. */
#include <ins_gnss_core.h>
#include <gnss_generator.h>
#include <imu_generator.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace ins_ndt_fdie;

struct Result {
  std::string name;
  long samples = 0;
  double seconds = 0.0;      ///< wall clock
  double cpu_seconds = 0.0;  ///< process CPU time (robust against other load on the machine)
  double rate() const { return samples / seconds; }
  double cpuRate() const { return samples / cpu_seconds; }
};

Result run(const std::string& name, ins::InsGnssParams params, const sim::SplineTrajectory& loop,
           const std::vector<ImuSample>& imu, const std::vector<sim::GnssEpoch>& gnss,
           const Geodetic& datum) {
  ins::InsGnssCore core(params);
  core.setDatum(datum);
  core.initializeFromReference(loop.at(0.0).navState());
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  size_t g = 0;
  for (const ImuSample& sample : imu) {
    while (g < gnss.size() && gnss[g].fix.t <= sample.t) {
      core.processGnssFix(gnss[g].fix);
      core.processGnssVelocity(gnss[g].velocity);
      ++g;
    }
    core.processImu(sample);
  }
  const auto end = std::chrono::steady_clock::now();
  const std::clock_t cpu_end = std::clock();
  Result r;
  r.name = name;
  r.samples = static_cast<long>(imu.size());
  r.seconds = std::chrono::duration<double>(end - start).count();
  r.cpu_seconds = static_cast<double>(cpu_end - cpu_start) / CLOCKS_PER_SEC;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const Geodetic datum{37.721, -122.4723, 31.6};
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 400.0, 200.0, 12.0, 6);
  sim::ImuGenerator imu_generator(datum, sim::ImuGeneratorParams{});
  sim::GnssGeneratorParams gnss_params;
  sim::GnssGenerator gnss_generator(datum, gnss_params);
  const double duration_s = 600.0;
  const std::vector<ImuSample> imu = imu_generator.generate(loop, 0.0, duration_s);
  const std::vector<sim::GnssEpoch> gnss = gnss_generator.generate(loop, 0.0, duration_s);

  std::vector<Result> results;
  ins::InsGnssParams params;
  results.push_back(run("default (Phi over 0.05 s, GNSS 10 Hz pos+vel, NHC 10 Hz)", params, loop,
                        imu, gnss, datum));
  params.covariance_propagation_interval_s = 0.0;
  results.push_back(run("P propagated every sample", params, loop, imu, gnss, datum));
  params.covariance_propagation_interval_s = 0.1;
  params.store_forward_pass = true;
  results.push_back(
      run("Phi over 0.1 s, storing the forward pass (RTS)", params, loop, imu, gnss, datum));

  std::printf("| configuration | IMU samples | wall s | samples/s (wall) | samples/s (CPU) |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const Result& r : results) {
    std::printf("| %s | %ld | %.3f | %.0f | %.0f |\n", r.name.c_str(), r.samples, r.seconds,
                r.rate(), r.cpuRate());
  }
  if (argc > 1) {
    std::ofstream json(argv[1]);
    json << "{\"benchmark\": \"ins_gnss_filter_throughput\", \"results\": [";
    for (size_t i = 0; i < results.size(); ++i) {
      json << (i ? ", " : "") << "{\"name\": \"" << results[i].name
           << "\", \"samples\": " << results[i].samples << ", \"seconds\": " << results[i].seconds
           << ", \"samples_per_s\": " << results[i].rate()
           << ", \"samples_per_cpu_s\": " << results[i].cpuRate() << "}";
    }
    json << "]}\n";
  }
  return 0;
}
