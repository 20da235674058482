/** @brief Accuracy of an estimated trajectory against a reference, in the layout of the paper's
 * Tables 4-6. */
#pragma once

#include <ins_ndt_fdie/trajectory.h>

#include <array>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** Error of the estimate at one epoch: estimate - reference, in the reference's local ENU. */
struct EpochError {
  double time_s = 0.0;
  double east_m = 0.0, north_m = 0.0, up_m = 0.0;
  double along_m = 0.0;       ///< along the reference heading (forward positive)
  double cross_m = 0.0;       ///< across it (right positive)
  double horizontal_m = 0.0;  ///< 2D
  double spatial_m = 0.0;     ///< 3D
};

enum class ErrorComponent { kEast = 0, kNorth, kUp, kAlong, kCross, k2D, k3D };
constexpr size_t kErrorComponentCount = 7;
const char* toString(ErrorComponent c);  ///< "E", "N", "U", "Along", "Cross", "2D", "3D"
double componentOf(const EpochError& e, ErrorComponent c);

/** Min/Max/Mean/STD over |error|; RMSE = sqrt(mean(error²)); Bias = mean(signed error). */
struct ErrorStatistics {
  double min = 0.0, max = 0.0, mean = 0.0, std = 0.0, rmse = 0.0, bias = 0.0;
  size_t count = 0;
};

/** Where the errors are computed (EvaluationOptions::epochs). */
enum class EvaluationEpochs {
  kAuto,      ///< the reference's epochs when it is sparser than the estimate, else the estimate's
  kEstimate,  ///< the estimate's epochs, the reference interpolated
  kReference  ///< the reference's epochs, the estimate interpolated
};
const char* toString(EvaluationEpochs epochs);  ///< "auto", "estimate", "reference"

struct EvaluationOptions {
  /** [s] the reference is interpolated only between epochs at most this far apart. */
  double max_reference_gap_s = 2.5;
  /** [m/s] below this reference speed, along/cross use the reference heading, else its course. */
  double min_speed_for_course_mps = 1.0;
  /**
   * A linearly interpolated sparse reference is off the true path by its chord error (1 Hz in a
   * turn: decimetres), which would be charged to a 10 Hz estimate. kAuto therefore evaluates at
   * the reference's own epochs (exact) when its median epoch interval is more than
   * `sparse_reference_ratio` times the estimate's, interpolating the denser estimate; a dense
   * reference (the simulator's 100 Hz truth) is interpolated to the estimate's epochs.
   */
  EvaluationEpochs epochs = EvaluationEpochs::kAuto;
  double sparse_reference_ratio = 1.5;
  /** [s] the estimate is interpolated only between epochs at most this far apart (at reference
   *  epochs); 0: 2.5 times the estimate's median epoch interval, so a gap of the estimate (a
   *  filter restart, a dropped output) is never bridged. */
  double max_estimate_gap_s = 0.0;
};

/** Errors of one solution. Throws std::runtime_error when no epoch overlaps the reference. */
struct SolutionEvaluation {
  std::string name;
  std::vector<EpochError> epochs;
  std::array<ErrorStatistics, kErrorComponentCount> stats;
  /** kEstimate or kReference: the epochs the errors are at (never kAuto after evaluation). */
  EvaluationEpochs evaluated_at = EvaluationEpochs::kEstimate;
  size_t estimate_epochs = 0;    ///< epochs in the estimate
  size_t reference_epochs = 0;   ///< epochs in the reference
  size_t outside_reference = 0;  ///< estimate epochs outside the reference span or in a gap
  size_t outside_estimate = 0;   ///< reference epochs outside the estimate span or in a gap
  size_t invalid_estimate = 0;   ///< estimate epochs with a non-finite time or position
  const ErrorStatistics& stat(ErrorComponent c) const { return stats[static_cast<size_t>(c)]; }
};

/**
 * Interpolates the reference at `time_s` (linear position, velocity and attitude with heading
 * wrap); false when outside the reference span or in a gap (never extrapolates).
 */
bool interpolateTrajectory(const Trajectory& reference, double time_s, double max_gap_s,
                           TrajectoryRecord& out);

/**
 * Evaluates `estimate` against `reference`: at the estimate's epochs with the reference
 * interpolated, or at the reference's epochs with the estimate interpolated (options.epochs).
 */
SolutionEvaluation evaluateSolution(const std::string& name, const Trajectory& reference,
                                    const Trajectory& estimate,
                                    const EvaluationOptions& options = {});

/** Median of the positive intervals between consecutive finite stamps; NaN with fewer than 2. */
double medianEpochInterval(const Trajectory& trajectory);

/** Non-finite values (along/cross without a reference direction) are skipped; all NaN if none. */
ErrorStatistics computeStatistics(const std::vector<EpochError>& epochs, ErrorComponent c);

/** (baseline - candidate) / baseline * 100 of the RMSE; NaN if the baseline RMSE is 0. */
double improvementPercent(double baseline_rmse, double candidate_rmse);

/**
 * Several solutions compared fairly: each evaluated at the reference's epochs (the estimate
 * interpolated, gaps never bridged), then every row restricted to the epochs all of them have.
 * A solution with a gap (an outage, a restart) otherwise sheds its worst epochs from its row
 * while another solution keeps them.
 */
struct CommonEpochEvaluation {
  size_t reference_epochs = 0;  ///< epochs in the reference
  size_t common_epochs = 0;     ///< reference epochs every solution covers
  /** Per solution, at the reference epochs it covers (its availability: epochs.size()). */
  std::vector<SolutionEvaluation> available;
  /** Per solution (same order), restricted to the common epochs. */
  std::vector<SolutionEvaluation> common;
};

/** A named trajectory, for evaluateOnCommonEpochs. */
struct NamedTrajectory {
  std::string name;
  Trajectory trajectory;
};

/** Throws std::runtime_error when some solution overlaps no reference epoch, or none is shared. */
CommonEpochEvaluation evaluateOnCommonEpochs(const Trajectory& reference,
                                             const std::vector<NamedTrajectory>& estimates,
                                             const EvaluationOptions& options = {});

/** A set of evaluated solutions and the one the improvement % is computed against. */
struct EvaluationReport {
  std::string title;
  std::string reference_path;
  std::string baseline;  ///< name of one of `solutions`
  std::vector<SolutionEvaluation> solutions;
  /** Optional (common_epochs == 0: not computed): the same solutions on shared epochs. */
  CommonEpochEvaluation common;
};

/** The common-epoch section of report.md: RMSE and max on the shared epochs, then each
 *  solution on the reference epochs it covers with its availability. Empty if not computed. */
std::string commonEpochsMarkdown(const CommonEpochEvaluation& common);
/** The same as a JSON object, or null if not computed. */
std::string commonEpochsJson(const CommonEpochEvaluation& common);

/** report.md: one Table-4/5/6-style table per solution and the improvement table. */
std::string reportMarkdown(const EvaluationReport& report);
/** report.json: every statistic, the improvement % in 2D and 3D of every solution. */
std::string reportJson(const EvaluationReport& report);
/** Writes report.md, report.json and errors_<name>.csv for every solution into `dir`. */
void writeReport(const EvaluationReport& report, const std::string& dir);
/** "errors_<name>.csv" with every character of `name` outside [A-Za-z0-9._-] replaced by '_'. */
std::string errorsCsvFileName(const std::string& solution_name);

}  // namespace ins_ndt_fdie
