/** @brief `ins_ndt_fdie bench ndt`: our P2D-NDT / IDM-NDT against pcl::NDT on one scan pair. */
#pragma once

#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct NdtBenchOptions {
  std::string target_pcd;
  std::string source_pcd;
  std::string reference_txt;  ///< 4x4 source -> target; empty: no errors, no basin
  std::string json_out;
  double voxel_m = 0.1;       ///< input voxel filter, the same points go to both matchers
  double resolution_m = 1.0;  ///< NDT resolution of both (IDM-NDT: 4r, 2r, r)
  int threads = 1;            ///< our extra timing run (1 and 2 threads are always reported)
  int repeats = 5;            ///< timing runs per method (median)
  bool basin = true;          ///< convergence basin (needs the reference)
  std::string neighbour_search = "direct7";
  double pcl_epsilon = 1e-4;  ///< pcl transformation epsilon (squared translation step, m^2)
  double pcl_step_m = 0.5;    ///< pcl max step length of the converging config (pcl default 0.1)
};

/**
 * Parses `--target T.pcd --source S.pcd [--reference R.txt] [--voxel 0.1] [--resolution 1.0]
 * [--threads N] [--repeats 5] [--no-basin] [--neighbours direct7] [--pcl-epsilon 1e-4]
 * [--pcl-step 0.5]
 * --json OUT.json` (argv[0] is the first flag). False with a message on a bad flag.
 */
bool parseNdtBenchArgs(const std::vector<std::string>& args, NdtBenchOptions* options,
                       std::string* error);

/**
 * Loads and voxel-filters both scans, runs ours (pure NDT at 1 and 2 threads and `threads`,
 * IDM-NDT) and pcl::NormalDistributionsTransform on the same points and resolution, measures
 * the convergence basin (0.5/1/2/3 m x 8 directions, +-5/10/15 deg yaw; success < 0.1 m and
 * < 0.5 deg), prints a Markdown table and writes JSON {"methods": {"ins_ndt_fdie": {...},
 * "ins_ndt_fdie_idm": {...}, "pcl_ndt": {...}}, "basin": {...}, ...}. @return exit code.
 */
int runNdtBench(const NdtBenchOptions& options);

}  // namespace ins_ndt_fdie
