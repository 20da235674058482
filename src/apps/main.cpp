/** @brief `ins_ndt_fdie` program: dispatches to the run / eval / params / sim subcommands. */
#include "command_line.h"

#include <iostream>

namespace {

const char* kUsage =
    "usage: ins_ndt_fdie <command> [options]\n"
    "commands:\n"
    "  run   --pipeline P.yaml (--bag B.bag | --rawlog R.rawlog | --scenario S.yaml)\n"
    "        [--reference R.csv] [--topic ROLE=/topic ...] --out DIR   run a pipeline offline\n"
    "  eval  --reference R.csv --estimate [NAME=]E.csv [...] [--baseline NAME] --out DIR\n"
    "                                                  evaluate trajectories\n"
    "  params --class CLASS [--module libX.so]         print a plugin's default parameters\n"
    "  bench NAME [ARGS...]                            run a benchmark (ndt, ins_throughput, ...)\n"
    "  sim   --scenario S.yaml --out DIR              simulate a drive: bag, truth, world\n"
    "  inject --in B.bag --out B2.bag --fault KIND[:k=v,...]   a bag copy with sensor faults\n"
    "run 'ins_ndt_fdie <command> --help' for the options of a command\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "run") return ins_ndt_fdie::apps::runCommand(args);
  if (command == "eval") return ins_ndt_fdie::apps::evalCommand(args);
  if (command == "params") return ins_ndt_fdie::apps::paramsCommand(args);
  if (command == "bench") return ins_ndt_fdie::apps::benchCommand(args);
  if (command == "sim") return ins_ndt_fdie::apps::simCommand(args);
  if (command == "inject") return ins_ndt_fdie::apps::injectCommand(args);
  std::cerr << "ins_ndt_fdie: unknown command '" << command << "'\n" << kUsage;
  return 2;
}
