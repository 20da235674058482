/**
 * @brief Benchmark: CPU time per epoch of the protection levels (pose extraction of the primary
 * and the sub-filters, solution separation over 4 axes, alert limits): IntegrityEvaluator on
 * seeded random states with 1 and 2 sub-filters. Writes Markdown and JSON.
 *
 * usage: ins_ndt_fdie_bench_integrity [--epochs N] [--md OUT.md] [--json OUT.json]
 */
#include "integrity_evaluator.h"

#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace ins_ndt_fdie;

NavState randomState(std::mt19937_64& rng, double t, double sigma_m) {
  std::normal_distribution<double> normal(0.0, 1.0);
  NavState s;
  s.t = t;
  s.position_enu_m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 100.0;
  s.attitude = Eigen::AngleAxisd(normal(rng), Eigen::Vector3d::UnitZ());
  Eigen::Matrix<double, 9, 9> a = Eigen::Matrix<double, 9, 9>::Random() * sigma_m;
  s.covariance = a * a.transpose() + Eigen::Matrix<double, 9, 9>::Identity() * 1e-4;
  return s;
}

struct Result {
  int sub_filters = 0;
  long epochs = 0;
  double cpu_s = 0.0;
  long available = 0;
  double usPerEpoch() const { return 1e6 * cpu_s / static_cast<double>(epochs); }
};

Result run(int sub_filters, long epochs) {
  integrity::IntegrityMonitorParams params;
  params.gnss_excluded_solution = sub_filters > 1 ? "ins_lidar" : "";
  integrity::IntegrityEvaluator evaluator(params);
  std::mt19937_64 rng(17);
  std::vector<NavState> primaries;
  std::vector<std::vector<std::optional<NavState>>> subs;
  for (long k = 0; k < epochs; ++k) {
    primaries.push_back(randomState(rng, 0.1 * k, 0.05));
    subs.emplace_back();
    for (int j = 0; j < sub_filters; ++j) subs.back().push_back(randomState(rng, 0.1 * k, 0.1));
  }
  Result r;
  r.sub_filters = sub_filters;
  r.epochs = epochs;
  const std::clock_t start = std::clock();
  for (long k = 0; k < epochs; ++k)
    r.available += evaluator.evaluate(primaries[k], subs[k]).available;
  r.cpu_s = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  long epochs = 200000;
  std::string md_path, json_path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--epochs")
      epochs = std::atol(argv[i + 1]);
    else if (key == "--md")
      md_path = argv[i + 1];
    else if (key == "--json")
      json_path = argv[i + 1];
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  if (epochs <= 0) return 2;
  std::string md =
      "# Protection-level computation time\n\n"
      "IntegrityEvaluator::evaluate per epoch (4 axes, CPU time, random states).\n\n"
      "| sub-filters | epochs | CPU us / epoch |\n|---|---|---|\n";
  std::string json = "{\"results\": [";
  for (int sub_filters : {1, 2}) {
    const Result r = run(sub_filters, epochs);
    char line[200];
    std::snprintf(line, sizeof(line), "| %d | %ld | %.3f |\n", r.sub_filters, r.epochs,
                  r.usPerEpoch());
    md += line;
    std::snprintf(line, sizeof(line),
                  "%s{\"sub_filters\": %d, \"epochs\": %ld, \"cpu_us_per_epoch\": %.4f}",
                  sub_filters > 1 ? ", " : "", r.sub_filters, r.epochs, r.usPerEpoch());
    json += line;
    std::fprintf(stderr, "%d sub-filter(s): %.3f us per epoch\n", sub_filters, r.usPerEpoch());
  }
  json += "]}\n";
  std::printf("%s", md.c_str());
  if (!md_path.empty()) std::ofstream(md_path) << md;
  if (!json_path.empty()) std::ofstream(json_path) << json;
  return 0;
}
