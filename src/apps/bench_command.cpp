/** @brief `ins_ndt_fdie bench NAME ...`: runs the benchmark program ins_ndt_fdie_bench_NAME. */
#include "command_line.h"

#include <unistd.h>

#include <filesystem>
#include <iostream>

namespace ins_ndt_fdie::apps {

namespace {
const char* kBenchUsage =
    "usage: ins_ndt_fdie bench NAME [ARGS...]\n"
    "  runs the benchmark program ins_ndt_fdie_bench_NAME installed beside this program, e.g.\n"
    "    bench ndt --target T.pcd --source S.pcd [--reference R.txt] --json OUT.json\n"
    "    bench ndt_sim [--scenario S.yaml] [--duration S] [--out DIR] --json OUT.json\n"
    "    bench fdie [--scenario S.yaml ...] [--seeds own,1-10] [--pipeline P.yaml ...] [--duration "
    "S]\n"
    "               [--md OUT.md] [--json OUT.json]\n"
    "    bench ins_throughput | ins_consistency [RUNS] [GRADE]\n"
    "    bench ins_outage PIPELINE.yaml BAG REFERENCE [OUT.json]\n"
    "    bench ins_urbannav --data DIR --pipeline P.yaml [--initial-state-from-reference] ...\n"
    "    bench sim [SCENARIO] [--azimuth-step DEG (0.2; 0: the scenario's)] [--stride N] [--json "
    "F]\n"
    "    bench faults [--scenario S.yaml] [--pipelines A.yaml,B.yaml] [--faults F;G] [--md F]\n"
    "  benchmarks print Markdown tables and write JSON (see bench/results/)\n";
}  // namespace

int benchCommand(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << kBenchUsage;
    return args.empty() ? 2 : 0;
  }
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  const std::filesystem::path program = self.parent_path() / ("ins_ndt_fdie_bench_" + args[0]);
  if (!std::filesystem::exists(program)) {
    std::cerr << "ins_ndt_fdie bench: no benchmark '" << args[0] << "' (" << program.string()
              << " does not exist)\n"
              << kBenchUsage;
    return 2;
  }
  std::vector<std::string> argv_strings = {program.string()};
  argv_strings.insert(argv_strings.end(), args.begin() + 1, args.end());
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  execv(program.c_str(), argv.data());
  std::cerr << "ins_ndt_fdie bench: cannot run " << program.string() << "\n";
  return 1;
}

}  // namespace ins_ndt_fdie::apps
