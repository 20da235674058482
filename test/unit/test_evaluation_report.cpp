/** @brief Known-answer tests of the error statistics, the reports and the common epochs. */
#include "evaluation_test_support.h"

#include <gtest/gtest.h>

namespace ins_ndt_fdie {
namespace {

using namespace evaluation_test;

TEST(EvaluationErrors, NonOverlapNamesBothSpans) {
  const Trajectory reference = straightReference(11, 10.0, 90.0);
  Trajectory estimate = offsetEstimate(reference, 0, 0, 0);
  for (TrajectoryRecord& r : estimate) r.time_s += 20.0;
  try {
    evaluateSolution("late", reference, estimate);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(hasText(e.what(),
                        "estimate 'late' [20.000, 30.000] does not overlap the "
                        "reference [0.000, 10.000]"));
  }
}

TEST(EvaluationErrors, EmptyOrUnorderedInputsAreClearErrors) {
  const Trajectory reference = straightReference(3, 10.0, 90.0);
  try {
    evaluateSolution("none", reference, {});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(hasText(e.what(), "estimate 'none' is empty"));
  }
  try {
    evaluateSolution("any", {}, reference);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(hasText(e.what(), "reference trajectory is empty"));
  }
  Trajectory unordered = reference;
  std::swap(unordered[1], unordered[2]);
  EXPECT_THROW(evaluateSolution("any", unordered, reference), std::runtime_error);
}

TEST(EvaluationStatistics, KnownSeries) {
  const ErrorStatistics s =
      computeStatistics({errorWithEast(3.0), errorWithEast(-4.0)}, ErrorComponent::kEast);
  EXPECT_EQ(s.count, 2u);
  EXPECT_DOUBLE_EQ(s.min, 3.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.mean, 3.5);
  EXPECT_DOUBLE_EQ(s.std, 0.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(s.bias, -0.5);

  const ErrorStatistics none = computeStatistics({}, ErrorComponent::kEast);
  EXPECT_EQ(none.count, 0u);
  EXPECT_TRUE(std::isnan(none.rmse));
  EXPECT_STREQ(toString(ErrorComponent::kCross), "Cross");
  EXPECT_STREQ(toString(ErrorComponent::k3D), "3D");
}

TEST(EvaluationStatistics, ImprovementPercent) {
  EXPECT_DOUBLE_EQ(improvementPercent(1.0, 0.89), 11.0);
  EXPECT_DOUBLE_EQ(improvementPercent(0.5, 1.5), -200.0);
  EXPECT_DOUBLE_EQ(improvementPercent(2.0, 2.0), 0.0);
  EXPECT_TRUE(std::isnan(improvementPercent(0.0, 1.0)));
  EXPECT_TRUE(std::isnan(improvementPercent(kNaN, 1.0)));
}

/** Baseline with 2 m north errors, a candidate with 1 m, and along/cross unknown for it. */
EvaluationReport twoSolutionReport() {
  Trajectory reference = straightReference(5, 10.0, 90.0);
  EvaluationReport report;
  report.title = "Table \"4\"\nurban";
  report.reference_path = "ref.csv";
  report.baseline = "INS/GNSS";
  report.solutions.push_back(
      evaluateSolution("INS/GNSS", reference, offsetEstimate(reference, 0.0, 2.0, 0.0)));
  for (TrajectoryRecord& r : reference) r.vel_east_mps = r.heading_deg = kNaN;
  report.solutions.push_back(
      evaluateSolution("+FI", reference, offsetEstimate(reference, 0.0, 1.0, 0.0)));
  return report;
}

TEST(EvaluationReport, JsonHasKeysAndNullForNaN) {
  const std::string json = reportJson(twoSolutionReport());
  EXPECT_TRUE(hasText(json, "\"title\": \"Table \\\"4\\\"\\nurban\""));
  EXPECT_TRUE(hasText(json, "\"baseline\": \"INS/GNSS\""));
  EXPECT_TRUE(hasText(json, "\"solutions\": {"));
  EXPECT_TRUE(hasText(json, "\"+FI\": {"));
  EXPECT_TRUE(hasText(json, "\"outside_reference\": 0"));
  EXPECT_TRUE(hasText(json, "\"Along\": {\"min\": null"));
  EXPECT_TRUE(hasText(json, "\"improvement_percent\": {\"2D\": 0, \"3D\": 0}"));  // baseline
  const size_t candidate = json.find("\"+FI\"");
  const std::string improvement_key = "\"improvement_percent\": {\"2D\": ";
  const size_t improvement = json.find(improvement_key, candidate);
  ASSERT_NE(improvement, std::string::npos);
  EXPECT_NEAR(std::stod(json.substr(improvement + improvement_key.size())), 50.0, 1e-6);
  for (const char* key : {"\"E\"", "\"N\"", "\"U\"", "\"Cross\"", "\"2D\"", "\"3D\"", "\"rmse\"",
                          "\"bias\"", "\"count\"", "\"std\""})
    EXPECT_TRUE(hasText(json, key));
  EXPECT_FALSE(hasText(json, "nan"));
}

TEST(EvaluationReport, MarkdownHasTablesAndImprovement) {
  const std::string md = reportMarkdown(twoSolutionReport());
  EXPECT_TRUE(hasText(md, "| Position error (m) | E | N | U | Along | Cross | 2D | 3D |"));
  EXPECT_TRUE(hasText(md, "| RMSE | 0.000 | 2.000 | 0.000 | 0.000 | 2.000 | 2.000 | 2.000 |"));
  EXPECT_TRUE(hasText(md, "## Improvement over INS/GNSS"));
  EXPECT_TRUE(hasText(md, "| +FI | 1.000 | 1.000 | 50.0% | 50.0% |"));
  EXPECT_TRUE(hasText(md, "Epochs evaluated: 5 of 5"));
}

TEST(EvaluationReport, UnknownBaselineIsAnError) {
  EvaluationReport report = twoSolutionReport();
  report.baseline = "nope";
  EXPECT_THROW(reportMarkdown(report), std::invalid_argument);
}

TEST(EvaluationReport, WritesFilesAndNamesBadDirectory) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("test_evaluation_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  writeReport(twoSolutionReport(), (dir / "nested").string());
  EXPECT_TRUE(std::filesystem::exists(dir / "nested" / "report.md"));
  EXPECT_TRUE(std::filesystem::exists(dir / "nested" / "report.json"));
  EXPECT_EQ(errorsCsvFileName("INS/GNSS"), "errors_INS_GNSS.csv");
  std::ifstream csv(dir / "nested" / "errors_INS_GNSS.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header, "time_s,east_m,north_m,up_m,along_m,cross_m,horizontal_m,spatial_m");
  EXPECT_TRUE(hasText(first, "0.000000,"));

  const std::string blocked = (dir / "nested" / "report.md" / "sub").string();
  try {
    writeReport(twoSolutionReport(), blocked);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(hasText(e.what(), blocked));
  }
  std::filesystem::remove_all(dir);
}

TEST(EvaluationCommonEpochs, EveryRowOnTheEpochsAllSolutionsCover) {
  // Solution a covers the whole drive 1 m north; b has a 5 s gap (its worst part, say) and
  // is 3 m north elsewhere: on common epochs both rows leave the gap out, and each solution's
  // own row reports its availability.
  const Trajectory reference = straightReference(21, 10.0, 90.0);
  const Trajectory a = offsetEstimate(reference, 0.0, 1.0, 0.0);
  Trajectory b;
  for (const TrajectoryRecord& r : offsetEstimate(reference, 0.0, 3.0, 0.0))
    if (r.time_s < 8.0 || r.time_s > 12.0) b.push_back(r);
  const CommonEpochEvaluation common = evaluateOnCommonEpochs(reference, {{"a", a}, {"b", b}});
  EXPECT_EQ(common.reference_epochs, 21u);
  EXPECT_EQ(common.common_epochs, 16u);  // 8..12 s lie in b's gap (more than 2.5 intervals)
  ASSERT_EQ(common.common.size(), 2u);
  EXPECT_EQ(common.available[0].epochs.size(), 21u);
  EXPECT_EQ(common.available[1].epochs.size(), 16u);
  for (const SolutionEvaluation& s : common.common) EXPECT_EQ(s.epochs.size(), 16u);
  EXPECT_NEAR(common.common[0].stat(ErrorComponent::kNorth).rmse, 1.0, 1e-6);
  EXPECT_NEAR(common.common[1].stat(ErrorComponent::kNorth).rmse, 3.0, 1e-6);
  const std::string md = commonEpochsMarkdown(common);
  EXPECT_NE(md.find("16 of 21 reference epochs"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | 0.000 | 3.000 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 16 | 76.2% |"), std::string::npos) << md;
  EXPECT_NE(commonEpochsJson(common).find("\"common_epochs\": 16"), std::string::npos);
}

TEST(EvaluationCommonEpochs, DisjointSolutionsAreAnError) {
  const Trajectory reference = straightReference(21, 10.0, 90.0);
  Trajectory early, late;
  for (const TrajectoryRecord& r : offsetEstimate(reference, 0.0, 0.0, 0.0))
    (r.time_s < 10.0 ? early : late).push_back(r);
  EXPECT_THROW(evaluateOnCommonEpochs(reference, {{"early", early}, {"late", late}}),
               std::runtime_error);
  EXPECT_EQ(commonEpochsMarkdown(CommonEpochEvaluation{}), "");
  EXPECT_EQ(commonEpochsJson(CommonEpochEvaluation{}), "null");
}
}  // namespace
}  // namespace ins_ndt_fdie
