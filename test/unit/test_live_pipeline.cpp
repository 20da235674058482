/**
 * @brief LivePipeline (the ROS host's core): pushed messages in any arrival order within the
 * reorder window give exactly the offline runner's solutions; a time jump back restarts.
 */
#include "sim_source.h"
#include "test_paths.h"

#include <ins_ndt_fdie/input_health.h>
#include <ins_ndt_fdie/live_pipeline.h>
#include <ins_ndt_fdie/pipeline.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace ins_ndt_fdie;

namespace {

/** The smoke drive's IMU and GNSS messages (no LiDAR: fast), in stamp order. */
class SmokeMessages : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = new PipelineConfig(
        PipelineConfig::fromFile(test::sourceDir() + "/launch_cfg/pipelines/ins_gnss_fi.yaml"));
    config_->topics.topic_by_role.erase("lidar");
    auto source = sim::SimSource::fromFile(test::sourceDir() + "/launch_cfg/scenarios/smoke.yaml",
                                           sim::SimSourceOptions::forTopics(config_->topics));
    messages_ = new std::vector<SensorMessage>();
    while (auto m = source->next()) messages_->push_back(*m);
    transforms_ = new std::vector<StaticTransform>(source->staticTransforms());
  }
  static void TearDownTestSuite() {
    delete config_;
    delete messages_;
    delete transforms_;
  }

  /** What `ins_ndt_fdie run` records for these messages stored in a bag (the bag reader's
   *  ordering buffer between the storage and the plugins). */
  static std::map<std::string, std::vector<NavSolution>> offline() {
    class StoredSource : public SensorSource {
     public:
      StoredSource(const std::vector<SensorMessage>& m, double window_s)
          : m_(m), buffer_(window_s, &stats_) {}
      std::optional<SensorMessage> next() override {
        while (true) {
          if (auto ready = buffer_.popReady()) return ready;
          if (i_ == m_.size()) return buffer_.popAny();
          buffer_.push(m_[i_++]);
        }
      }
      std::pair<Time, Time> timeSpan() const override { return {NAN, NAN}; }
      const InputStats& stats() const override { return stats_; }

     private:
      const std::vector<SensorMessage>& m_;
      size_t i_ = 0;
      InputStats stats_;
      TimeOrderingBuffer buffer_;
    } source(*messages_, config_->topics.reorder_window_s);
    Pipeline pipeline(*config_, "", *transforms_);
    pipeline.run(source);
    return pipeline.recorder().solutions();
  }

  /** Records what a live pipeline publishes (as the ROS host's event publisher would). */
  struct Recorder {
    explicit Recorder(LivePipeline& live) {
      live.onPipelineCreated([this](Pipeline& p) { solutions = &p.recorder().solutions(); });
    }
    const std::map<std::string, std::vector<NavSolution>>* solutions = nullptr;
  };

  static PipelineConfig* config_;
  static std::vector<SensorMessage>* messages_;
  static std::vector<StaticTransform>* transforms_;
};

PipelineConfig* SmokeMessages::config_ = nullptr;
std::vector<SensorMessage>* SmokeMessages::messages_ = nullptr;
std::vector<StaticTransform>* SmokeMessages::transforms_ = nullptr;

void expectSameSolutions(const std::map<std::string, std::vector<NavSolution>>& a,
                         const std::map<std::string, std::vector<NavSolution>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, epochs] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    const auto& other = b.at(name);
    ASSERT_EQ(epochs.size(), other.size()) << name;
    for (size_t i = 0; i < epochs.size(); ++i) {
      ASSERT_EQ(epochs[i].state.t, other[i].state.t) << name << " epoch " << i;
      ASSERT_EQ(epochs[i].state.position_enu_m, other[i].state.position_enu_m) << name << " " << i;
      ASSERT_EQ(epochs[i].state.attitude.coeffs(), other[i].state.attitude.coeffs()) << name;
    }
  }
}

/** Each GNSS message arrives `delay_s` late, behind the IMU samples after it (< the window). */
std::vector<SensorMessage> delayGnss(const std::vector<SensorMessage>& in, double delay_s) {
  std::vector<std::pair<double, SensorMessage>> arrival;
  for (const SensorMessage& m : in) {
    const bool gnss = !std::holds_alternative<ImuSample>(m.payload);
    arrival.emplace_back(stampOf(m.payload) + (gnss ? delay_s : 0.0), m);
  }
  std::stable_sort(arrival.begin(), arrival.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<SensorMessage> out;
  for (auto& [t, m] : arrival) out.push_back(std::move(m));
  return out;
}

}  // namespace

TEST_F(SmokeMessages, LateGnssWithinTheWindowGivesTheOfflineSolutionsExactly) {
  ASSERT_GT(messages_->size(), 1000u);
  const auto expected = offline();
  ASSERT_TRUE(expected.count(config_->primary_solution));
  LivePipeline live(*config_, "");
  live.addStaticTransforms(*transforms_);
  Recorder recorder(live);
  for (const SensorMessage& m : delayGnss(*messages_, 0.3)) EXPECT_TRUE(live.push(m));
  live.finish();
  ASSERT_NE(recorder.solutions, nullptr);
  EXPECT_EQ(live.stats().totalSkipped(), 0u) << live.stats().summary();
  EXPECT_EQ(live.restarts(), 0u);
  expectSameSolutions(expected, *recorder.solutions);
}

TEST_F(SmokeMessages, TimeJumpBackwardsRestartsThePlugins) {
  LivePipeline live(*config_, "", 1.0);
  live.addStaticTransforms(*transforms_);
  Recorder recorder(live);
  const size_t half = messages_->size() / 2;
  for (size_t i = 0; i < half; ++i) live.push((*messages_)[i]);
  // The bag played again from the start (rosbag play -l): one restart, then the full drive.
  EXPECT_FALSE(live.push(messages_->front()));
  for (size_t i = 1; i < messages_->size(); ++i) EXPECT_TRUE(live.push((*messages_)[i]));
  live.finish();
  EXPECT_EQ(live.restarts(), 1u);
  expectSameSolutions(offline(), *recorder.solutions);
}

TEST_F(SmokeMessages, SmallStepsBackAreCountedSkipsNotRestarts) {
  LivePipeline live(*config_, "", 1.0);
  for (size_t i = 0; i < 500; ++i) live.push((*messages_)[i]);
  // 0.9 s older than the newest: behind the last delivered message by less than the 1 s
  // threshold (the window is 0.5 s).
  const double old_t = stampOf((*messages_)[499].payload) - 0.9;
  const auto old =
      std::find_if(messages_->begin(), messages_->end(),
                   [old_t](const SensorMessage& m) { return stampOf(m.payload) >= old_t; });
  live.push(*old);
  EXPECT_EQ(live.restarts(), 0u);
  EXPECT_EQ(live.stats().totalSkipped(), 1u) << live.stats().summary();
}

TEST(InputHealth, SilentRequiredTopicIsAnErrorAndSkipsAWarning) {
  TopicMap topics;
  topics.topic_by_role = {{"imu", "/imu"}, {"lidar", "/points"}, {"gnss_fix", "/fix"}};
  topics.required_roles = {"imu", "lidar"};
  InputHealth health;
  health.configure(topics, 5.0);
  InputStats ordering;
  health.received("/imu", 0.0);
  health.received("/fix", 1.0);
  EXPECT_EQ(health.report(ordering).level, HealthLevel::kOk) << "not waited long enough yet";
  health.received("/imu", 6.0);
  const HealthReport silent = health.report(ordering);
  EXPECT_EQ(silent.level, HealthLevel::kError);
  EXPECT_NE(silent.reason.find("no messages on /points (lidar, required)"), std::string::npos)
      << silent.reason;
  EXPECT_EQ(health.newSkip(ordering), "");
  health.decodeStats().countSkip("/points", "empty_scan");
  EXPECT_EQ(health.newSkip(ordering), "/points: empty_scan");
  EXPECT_EQ(health.newSkip(ordering), "") << "reported once";
  ordering.countSkip("/imu", "stamp_backwards");
  EXPECT_EQ(health.newSkip(ordering), "/imu: stamp_backwards");
  const HealthReport skipped = health.report(ordering);
  EXPECT_EQ(skipped.values.at("skipped /points: empty_scan"), "1");
  EXPECT_EQ(skipped.values.at("received /imu"), "2");
}

TEST(InputHealth, WrongFrameIsASkipAndMissingExtrinsicsAreCounted) {
  TopicMap topics;
  topics.topic_by_role = {{"imu", "/imu"}, {"lidar", "/points"}};
  InputHealth health;
  health.configure(topics, 5.0);
  health.expectFrame("/points", "velodyne", "base_link");
  health.expectFrame("/imu", "base_link", "base_link");  // the body frame needs no tf
  EXPECT_TRUE(health.acceptFrame("/points", "velodyne"));
  EXPECT_FALSE(health.acceptFrame("/points", "camera"));
  EXPECT_TRUE(health.acceptFrame("/other", "anything")) << "streams without expectation";
  InputStats ordering;
  EXPECT_EQ(health.newSkip(ordering), "/points: wrong_frame_id 'camera' (expected 'velodyne')");
  health.received("/points", 0.0);
  EXPECT_EQ(health.missingTransform("/points"), "") << "no plugins built yet";
  health.pipelineCreated();  // without the transform
  EXPECT_EQ(health.missingTransform("/imu"), "");
  EXPECT_EQ(health.missingTransform("/points"), "no tf base_link <- velodyne for /points");
  health.received("/points", 0.1);
  health.received("/imu", 0.1);
  HealthReport h = health.report(ordering);
  EXPECT_EQ(h.level, HealthLevel::kWarn);
  EXPECT_EQ(h.values.at("without tf /points"), "2") << "the buffered one and the later one";
  EXPECT_EQ(h.values.count("without tf /imu"), 0u);
  EXPECT_NE(h.reason.find("no tf base_link <- velodyne for /points (2 messages)"),
            std::string::npos)
      << h.reason;
  StaticTransform lidar;
  lidar.parent = "base_link", lidar.child = "velodyne";
  health.transformsReceived({lidar});
  health.received("/points", 0.2);
  EXPECT_EQ(health.report(ordering).values.at("without tf /points"), "3")
      << "the running plugins still have no tf";
  health.pipelineCreated();  // a restart: built with it
  EXPECT_EQ(health.missingTransform("/points"), "");
  health.received("/points", 0.3);
  EXPECT_EQ(health.report(ordering).values.at("without tf /points"), "3") << "counts stop";
}
