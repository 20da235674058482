/** @brief TimeOrderingBuffer clock jumps: a bad stamp costs one message, a real jump none. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/sensor_source.h>

#include <cmath>
#include <functional>

using namespace ins_ndt_fdie;

namespace {

/** A stream of a simulated recording: name and rate. */
struct StreamSpec {
  std::string name;
  double rate_hz;
};

/** Maps a message's true time to the stamp it carries (the injected fault). */
using StampFault = std::function<double(const std::string& stream, double true_t)>;

struct FeedResult {
  InputStats stats;
  std::vector<double> popped_stamps;
  size_t pushed = 0;
};

/** Pushes 10 s of messages in arrival (true time) order, pops everything, collects stamps. */
FeedResult feed(const std::vector<StreamSpec>& streams, const StampFault& fault) {
  std::vector<std::pair<double, std::string>> arrivals;
  for (const auto& s : streams) {
    const int count = static_cast<int>(std::lround(10.0 * s.rate_hz));
    for (int i = 0; i < count; ++i) arrivals.emplace_back(i / s.rate_hz, s.name);
  }
  std::stable_sort(arrivals.begin(), arrivals.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  FeedResult result;
  TimeOrderingBuffer buffer(0.5, &result.stats);
  for (const auto& [true_t, name] : arrivals) {
    ImuSample s;
    s.t = fault(name, true_t);
    s.specific_force_mps2 = {0, 0, 9.8};
    buffer.push({name, s});
    ++result.pushed;
    while (auto m = buffer.popReady()) result.popped_stamps.push_back(stampOf(m->payload));
  }
  while (auto m = buffer.popAny()) result.popped_stamps.push_back(stampOf(m->payload));
  return result;
}

bool nonDecreasing(const std::vector<double>& v) { return std::is_sorted(v.begin(), v.end()); }

bool isMessage(const std::string& stream, double true_t, const std::string& s, double at) {
  return stream == s && std::abs(true_t - at) < 1e-9;
}

const std::vector<StreamSpec> kImuOnly = {{"/imu", 100.0}};
const std::vector<StreamSpec> kImuLidar = {{"/imu", 100.0}, {"/lidar", 10.0}};
const std::vector<StreamSpec> kImuGnss = {{"/imu", 100.0}, {"/fix", 1.0}};

class StampJumps : public ::testing::TestWithParam<std::vector<StreamSpec>> {};

}  // namespace

TEST_P(StampJumps, OneImuStampFarAheadCostsThatMessageOnly) {
  const FeedResult r = feed(GetParam(), [](const std::string& s, double t) {
    return isMessage(s, t, "/imu", 5.0) ? t + 1000.0 : t;
  });
  EXPECT_EQ(r.stats.skipped("/imu", skip_reason::kStampJump), 1u) << r.stats.summary();
  EXPECT_EQ(r.stats.totalSkipped(), 1u) << r.stats.summary();
  EXPECT_EQ(r.popped_stamps.size(), r.pushed - 1);
  EXPECT_TRUE(nonDecreasing(r.popped_stamps));
}

TEST_P(StampJumps, EveryClockJumpingTogetherLosesNothing) {
  // The recording paused at 5 s and resumed 100 s later: every stream jumps.
  const FeedResult r =
      feed(GetParam(), [](const std::string&, double t) { return t >= 5.0 ? t + 100.0 : t; });
  EXPECT_EQ(r.stats.totalSkipped(), 0u) << r.stats.summary();
  EXPECT_EQ(r.popped_stamps.size(), r.pushed);
  EXPECT_TRUE(nonDecreasing(r.popped_stamps));
}

TEST_P(StampJumps, OneStreamAheadForASecondLosesOnlyThatSecondOfIt) {
  // The IMU clock runs 50 s ahead from 5 s to 6 s, then comes back.
  const FeedResult r = feed(GetParam(), [](const std::string& s, double t) {
    return s == "/imu" && t >= 5.0 && t < 6.0 - 1e-9 ? t + 50.0 : t;
  });
  const bool imu_only = GetParam().size() == 1;
  if (imu_only) {
    // Nothing contradicts a lone stream: it is a genuine jump forward, then the stamps go back.
    EXPECT_EQ(r.stats.skipped("/imu", skip_reason::kStampJump), 0u) << r.stats.summary();
  } else {
    EXPECT_EQ(r.stats.skipped("/imu", skip_reason::kStampJump), 100u) << r.stats.summary();
    EXPECT_EQ(r.stats.totalSkipped(), 100u) << r.stats.summary();
    EXPECT_EQ(r.popped_stamps.size(), r.pushed - 100);
    for (const auto& s : GetParam())
      if (s.name != "/imu") EXPECT_EQ(r.stats.accepted(s.name), 10 * s.rate_hz);
  }
  EXPECT_TRUE(nonDecreasing(r.popped_stamps));
}

TEST_P(StampJumps, AStampAheadAtTheEndOfTheInputIsKept) {
  const FeedResult r = feed(GetParam(), [](const std::string& s, double t) {
    return isMessage(s, t, "/imu", 9.99) ? t + 1000.0 : t;
  });
  EXPECT_EQ(r.stats.totalSkipped(), 0u) << r.stats.summary();
  EXPECT_EQ(r.popped_stamps.size(), r.pushed);
  EXPECT_DOUBLE_EQ(r.popped_stamps.back(), 1009.99);
}

INSTANTIATE_TEST_SUITE_P(Streams, StampJumps, ::testing::Values(kImuOnly, kImuLidar, kImuGnss),
                         [](const auto& info) {
                           std::string name;
                           for (const auto& s : info.param) name += s.name.substr(1);
                           return name;
                         });

TEST(StampJumps, AStreamStuckAheadWithTheOthersSilentIsAcceptedAfterTwiceTheThreshold) {
  InputStats stats;
  TimeOrderingBuffer buffer(0.5, &stats, 1.0);
  SensorMessage fix;
  fix.stream = "/fix";
  GnssFix f;
  f.t = 0.0;
  f.status = GnssFixStatus::kSingle;
  fix.payload = f;
  buffer.push(fix);
  for (int i = 0; i <= 300; ++i) {
    ImuSample s;
    s.t = 100.0 + 0.01 * i;
    buffer.push({"/imu", s});
  }
  EXPECT_EQ(stats.totalSkipped(), 0u) << stats.summary();
  size_t popped = 0;
  while (buffer.popAny()) ++popped;
  EXPECT_EQ(popped, 302u);
}
