/**
 * @brief The split deployment's core without ROS: the smoke drive through a pipeline split into
 * PipelineParts (one per plugin kind) that exchange their messages through PipelineEvent
 * conversions in a random interleaving (as the nodelet manager's threads may) gives the
 * solutions of the whole pipeline, for the unaided INS/GNSS+FI -> NDT -> FDE pipeline and the
 * LiDAR-aided one whose cycle (filter -> NDT -> FDE -> filter) crosses three parts; and the
 * drive played twice (a time jump back, as `rosbag play -l`): every part restarts once, together,
 * and the solutions are the whole pipeline's of the second play.
 */
#include "part_message_conversions.h"
#include "sim_source.h"
#include "test_paths.h"

#include <ins_ndt_fdie/live_pipeline.h>
#include <ins_ndt_fdie/pipeline_part.h>

#include <gtest/gtest.h>

#include <deque>
#include <random>

namespace ins_ndt_fdie {
namespace {

struct SplitCase {
  std::string pipeline;                         ///< path in the source tree
  std::vector<std::vector<std::string>> parts;  ///< plugins per part
  unsigned seed;                                ///< of the interleaving
  int plays = 1;                                ///< the drive played this many times in a row
};

/** Parts connected by FIFO topics (one per publishing plugin), run in a random interleaving. */
class PartsUnderTest {
 public:
  PartsUnderTest(const PipelineConfig& config, const SplitCase& c,
                 const std::vector<StaticTransform>& transforms)
      : rng_(c.seed) {
    for (size_t i = 0; i < c.parts.size(); ++i) {
      parts_.push_back(std::make_unique<PipelinePart>(
          config, c.parts[i], "", [this](const PartMessage& m) { publish(m); }));
      parts_.back()->addStaticTransforms(transforms);
      for (const std::string& plugin : parts_.back()->observedRemotePlugins())
        subscribers_[plugin].push_back(i);
    }
    inbox_.resize(parts_.size());
  }

  /** Every part gets `inputs` (each at its own pace), then the inputs end. */
  void run(const std::vector<SensorMessage>& inputs) {
    std::vector<size_t> next(parts_.size(), 0);
    bool finished_called = false;
    while (true) {
      std::vector<std::pair<size_t, std::string>> actions;  // (part, "" = input | topic)
      for (size_t i = 0; i < parts_.size(); ++i) {
        if (parts_[i]->observesSensors() && next[i] < inputs.size()) actions.emplace_back(i, "");
        for (const auto& [topic, queue] : inbox_[i])
          if (!queue.empty()) actions.emplace_back(i, topic);
      }
      if (actions.empty()) {
        if (finished_called) break;
        parts_.front()->finish();  // the others learn it from the marks
        finished_called = true;
        continue;
      }
      const auto [part, topic] = actions[rng_() % actions.size()];
      if (topic.empty()) {
        parts_[part]->push(inputs[next[part]++]);
      } else {
        PartMessage m = std::move(inbox_[part][topic].front());
        inbox_[part][topic].pop_front();
        parts_[part]->receive(m);
      }
    }
  }

  const std::vector<std::unique_ptr<PipelinePart>>& parts() const { return parts_; }

 private:
  void publish(const PartMessage& m) {
    const auto message = ros_conversions::toRos(m, ros_conversions::Frames{});
    for (size_t part : subscribers_[m.plugin])
      inbox_[part][m.plugin].push_back(ros_conversions::fromRos(message));
  }

  std::mt19937 rng_;
  std::vector<std::unique_ptr<PipelinePart>> parts_;
  std::map<std::string, std::vector<size_t>> subscribers_;
  std::vector<std::map<std::string, std::deque<PartMessage>>> inbox_;
};

class PipelineParts : public ::testing::TestWithParam<SplitCase> {};

TEST_P(PipelineParts, GiveTheWholePipelinesSolutions) {
  const PipelineConfig config =
      PipelineConfig::fromFile(test::sourceDir() + "/" + GetParam().pipeline);
  auto source = sim::SimSource::fromFile(test::sourceDir() + "/launch_cfg/scenarios/smoke.yaml",
                                         sim::SimSourceOptions::forTopics(config.topics));
  std::vector<SensorMessage> drive;
  while (auto m = source->next()) drive.push_back(*m);
  std::vector<SensorMessage> inputs;
  for (int play = 0; play < GetParam().plays; ++play)
    inputs.insert(inputs.end(), drive.begin(), drive.end());

  LivePipeline whole(config, "");
  whole.addStaticTransforms(source->staticTransforms());
  for (const SensorMessage& m : inputs) whole.push(m);
  whole.finish();
  ASSERT_EQ(whole.restarts(), static_cast<size_t>(GetParam().plays - 1));
  const auto& expected = whole.pipeline()->recorder().solutions();

  PartsUnderTest split(config, GetParam(), source->staticTransforms());
  split.run(inputs);
  std::map<std::string, std::vector<NavSolution>> got;
  for (const auto& part : split.parts()) {
    EXPECT_TRUE(part->finished()) << part->waitingFor();
    EXPECT_EQ(part->lateEvents(), 0u);
    EXPECT_EQ(part->generation(), static_cast<uint32_t>(GetParam().plays - 1));
    size_t before_restart = 0;
    for (const auto& [stream_reason, count] : part->stats().skippedByReason())
      if (stream_reason.find(": before_restart") != std::string::npos) before_restart += count;
    std::printf(
        "part of %s: %u restarts, %zu stale messages, %zu own inputs of the old play "
        "dropped after a restart told by another part\n",
        part->pipeline()->plugins().front()->name().c_str(), part->generation(),
        part->staleMessages(), before_restart);
    ASSERT_NE(part->pipeline(), nullptr);
    for (const auto& [name, epochs] : part->pipeline()->recorder().solutions()) got[name] = epochs;
  }
  ASSERT_GE(expected.size(), 3u);
  if (expected.count("ins_gnss_lidar")) {  // the cycle matters: the feedback moves the filter
    const auto& aided = expected.at("ins_gnss_lidar");
    const auto& unaided = expected.at("ins_gnss_fi");
    double largest_m = 0.0;
    for (size_t i = 0; i < std::min(aided.size(), unaided.size()); ++i)
      largest_m = std::max(
          largest_m, (aided[i].state.position_enu_m - unaided[i].state.position_enu_m).norm());
    std::printf("aided vs unaided filter: largest difference %.3g m\n", largest_m);
    EXPECT_GT(largest_m, 0.01) << "no registration was fed back: the cycle is not tested";
  }
  for (const auto& [name, epochs] : expected) {
    ASSERT_EQ(got[name].size(), epochs.size()) << name;
    double worst_m = 0.0;
    for (size_t i = 0; i < epochs.size(); ++i) {
      EXPECT_EQ(got[name][i].state.t, epochs[i].state.t) << name << " epoch " << i;
      worst_m = std::max(
          worst_m, (got[name][i].state.position_enu_m - epochs[i].state.position_enu_m).norm());
    }
    std::printf("%s: %zu epochs, largest difference %.3g m\n", name.c_str(), epochs.size(),
                worst_m);
    EXPECT_LE(worst_m, 1e-6) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    SplitDeployment, PipelineParts,
    ::testing::Values(
        SplitCase{"launch_cfg/pipelines/ins_gnss_fi_ndt_fde.yaml",
                  {{"ins_gnss_fi"}, {"ndt"}, {"fdie"}},
                  1},
        // The primary pipeline with the NDT starting at once: on the short smoke drive the
        // shipped one registers no scan and feeds nothing back (see the file).
        SplitCase{"test/rostest/ins_gnss_lidar_ndt_from_start.yaml",
                  {{"ins_gnss_lidar", "ins_gnss_fi"}, {"ndt"}, {"fdie", "integrity"}},
                  2},
        SplitCase{"test/rostest/ins_gnss_lidar_ndt_from_start.yaml",
                  {{"ins_gnss_lidar", "ins_gnss_fi"}, {"ndt"}, {"integrity"}, {"fdie"}},
                  3},
        // Played twice; the NDT's part also reads the inputs, so it hears of the restart from
        // the filter's part or sees the jump itself, whichever comes first.
        SplitCase{"launch_cfg/pipelines/ins_gnss_fi_ndt_fde.yaml",
                  {{"ins_gnss_fi"}, {"ndt"}, {"fdie"}},
                  4,
                  2},
        SplitCase{"test/rostest/ins_gnss_lidar_ndt_from_start.yaml",
                  {{"ins_gnss_lidar", "ins_gnss_fi"}, {"ndt"}, {"fdie", "integrity"}},
                  5,
                  2}));

}  // namespace
}  // namespace ins_ndt_fdie
