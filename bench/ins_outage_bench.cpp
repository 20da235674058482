/** @brief GNSS-outage benchmark on a real bag: largest 2D error inside each outage per aiding set.
 */
#include <ins_ndt_fdie/bag_source.h>
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/evaluation.h>
#include <ins_ndt_fdie/pipeline.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

using namespace ins_ndt_fdie;
using mrpt::containers::yaml;

namespace {

/** Drops GNSS messages inside [start, start + duration) of the data (relative to its start). */
class GnssOutageSource : public SensorSource {
 public:
  GnssOutageSource(std::unique_ptr<SensorSource> inner, double start_s, double duration_s)
      : inner_(std::move(inner)), start_s_(start_s), duration_s_(duration_s) {}
  std::optional<SensorMessage> next() override {
    while (auto m = inner_->next()) {
      const double t = stampOf(m->payload);
      if (std::isnan(t0_)) t0_ = t;
      const bool gnss = std::holds_alternative<GnssFix>(m->payload) ||
                        std::holds_alternative<GnssVelocity>(m->payload);
      if (gnss && t - t0_ >= start_s_ && t - t0_ < start_s_ + duration_s_) continue;
      return m;
    }
    return std::nullopt;
  }
  std::pair<Time, Time> timeSpan() const override { return inner_->timeSpan(); }
  const InputStats& stats() const override { return inner_->stats(); }
  double dataStart() const { return t0_; }

 private:
  std::unique_ptr<SensorSource> inner_;
  double start_s_, duration_s_, t0_ = NAN;
};

struct Aiding {
  const char* name;
  const char* filter_overrides;
};

double maxErrorInside(const SolutionEvaluation& e, double t0, double t1) {
  double worst = 0.0;
  for (const EpochError& epoch : e.epochs)
    if (epoch.time_s >= t0 && epoch.time_s < t1) worst = std::max(worst, epoch.horizontal_m);
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: ins_ndt_fdie bench ins_outage PIPELINE.yaml BAG REFERENCE [OUT.json]\n"
                 "  e.g. launch_cfg/pipelines/ins_gnss.yaml ../shared/data/real/comma2k19_highway/"
                 "{drive.bag,reference.csv}\n";
    return 2;
  }
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') {  // e.g. a --md meant for another bench: not a file name here
      std::cerr << "bench ins_outage: unknown option " << argv[i]
                << " (arguments: PIPELINE.yaml BAG REFERENCE [OUT.json])\n";
      return 2;
    }
  }
  const std::string pipeline_path = argv[1], bag = argv[2];
  const Trajectory reference = readTrajectoryCsv(argv[3]);
  const std::vector<std::pair<double, double>> outages = {{25, 10}, {35, 10}, {45, 10}, {35, 20}};
  const std::vector<Aiding> aidings = {
      {"INS only", "{use_nhc: false, use_vehicle_speed: false, use_zupt: false, use_zihr: false}"},
      {"+NHC", "{use_nhc: true, use_vehicle_speed: false}"},
      {"+NHC+speed", "{use_nhc: true, use_vehicle_speed: true}"}};
  std::ostringstream json;
  json << "{\"bag\": \"" << bag << "\", \"runs\": [";
  std::cout << "| IMU topic | aiding | 25 s + 10 s | 35 s + 10 s | 45 s + 10 s | 35 s + 20 s |\n"
               "|---|---|---:|---:|---:|---:|\n";
  bool first = true;
  for (const std::string imu_topic : {"/imu/data", "/imu/data_raw"}) {
    for (const Aiding& aiding : aidings) {
      std::cout << "| " << imu_topic << " | " << aiding.name << " |";
      for (const auto& [start_s, duration_s] : outages) {
        PipelineConfig config = PipelineConfig::fromFile(pipeline_path);
        config.topics.topic_by_role["imu"] = imu_topic;
        for (PluginSpec& p : config.plugins)
          if (p.params.has("filter"))
            p.params = mergeYamlMaps(
                p.params, yaml::FromText(std::string("filter: ") + aiding.filter_overrides));
        Pipeline pipeline(config);
        for (const auto& plugin : pipeline.plugins())
          plugin->setMinLoggingLevel(mrpt::system::LVL_WARN);
        GnssOutageSource source(std::make_unique<BagSource>(bag, config.topics), start_s,
                                duration_s);
        pipeline.run(source);
        const Trajectory estimate =
            pipeline.recorder().trajectory(config.primary_solution, pipeline.context().datum);
        const SolutionEvaluation e = evaluateSolution(config.primary_solution, reference, estimate);
        const double t0 = source.dataStart() + start_s;
        const double worst = maxErrorInside(e, t0, t0 + duration_s);
        std::printf(" %.2f |", worst);
        std::fflush(stdout);
        json << (first ? "" : ", ") << "{\"imu\": \"" << imu_topic << "\", \"aiding\": \""
             << aiding.name << "\", \"outage_start_s\": " << start_s
             << ", \"outage_s\": " << duration_s << ", \"max_2d_error_m\": " << worst << "}";
        first = false;
      }
      std::cout << "\n";
    }
  }
  json << "]}\n";
  if (argc > 4) std::ofstream(argv[4]) << json.str();
  return 0;
}
