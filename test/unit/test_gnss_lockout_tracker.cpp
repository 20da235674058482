/** @brief GnssLockoutTracker: lock-out start at the N-th consecutive GNSS rejection, end at a
 * fusion. */
#include "gnss_lockout_tracker.h"

#include <gtest/gtest.h>

using namespace ins_ndt_fdie::ins;

namespace {

UpdateDecision decision(double t, UpdateKind kind, DecisionReason reason) {
  UpdateDecision d;
  d.t = t;
  d.kind = kind;
  d.reason = reason;
  d.accepted = reason == DecisionReason::kAccepted || reason == DecisionReason::kAcceptedUngated ||
               reason == DecisionReason::kReadmittedAfterLockout;
  return d;
}

}  // namespace

TEST(GnssLockoutTracker, StartsAtTheNthRejectionAndEndsAtTheNextFusion) {
  GnssLockoutTracker tracker(3);
  std::vector<UpdateDecision> d;
  d.push_back(decision(1.0, UpdateKind::kGnssHorizontal, DecisionReason::kRejectedChi2));
  d.push_back(decision(1.05, UpdateKind::kNhc, DecisionReason::kAccepted));  // not GNSS: ignored
  d.push_back(decision(2.0, UpdateKind::kGnssHorizontal, DecisionReason::kRejectedChi2));
  EXPECT_TRUE(tracker.add(d).empty());
  EXPECT_FALSE(tracker.lockedOut());
  const auto started =
      tracker.add({decision(3.0, UpdateKind::kGnssHorizontal, DecisionReason::kRejectedChi2),
                   decision(4.0, UpdateKind::kGnssHorizontal, DecisionReason::kRejectedChi2)});
  ASSERT_EQ(started.size(), 1u);
  EXPECT_EQ(started[0].t, 3.0);
  EXPECT_TRUE(started[0].started);
  EXPECT_EQ(started[0].kind, "gnss_horizontal");
  EXPECT_TRUE(tracker.lockedOut());
  const auto ended = tracker.add(
      {decision(5.0, UpdateKind::kGnssHorizontal, DecisionReason::kReadmittedAfterLockout)});
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].t, 5.0);
  EXPECT_FALSE(ended[0].started);
  EXPECT_FALSE(tracker.lockedOut());
  EXPECT_EQ(tracker.lockouts(), 1);
}

TEST(GnssLockoutTracker, KindsAreSeparateAndAFusionRestartsTheCount) {
  GnssLockoutTracker tracker(2);
  const auto none = tracker.add(
      {decision(1.0, UpdateKind::kGnssVertical, DecisionReason::kRejectedChi2),
       decision(1.0, UpdateKind::kGnssHorizontal, DecisionReason::kRejectedChi2),
       decision(2.0, UpdateKind::kGnssVertical, DecisionReason::kAccepted),
       decision(3.0, UpdateKind::kGnssVertical, DecisionReason::kRejectedChi2),
       decision(3.5, UpdateKind::kGnssVelocity, DecisionReason::kRejectedChi2)});  // not position
  EXPECT_TRUE(none.empty());
  const auto started =
      tracker.add({decision(4.0, UpdateKind::kGnssHorizontal, DecisionReason::kRejectedChi2),
                   decision(4.0, UpdateKind::kGnssVertical, DecisionReason::kRejectedChi2)});
  ASSERT_EQ(started.size(), 2u);
  EXPECT_EQ(started[0].kind, "gnss_horizontal");
  EXPECT_EQ(started[1].kind, "gnss_vertical");
  // an invalid or numerically failed fix neither extends nor ends the lock-out
  EXPECT_TRUE(
      tracker.add({decision(5.0, UpdateKind::kGnssVertical, DecisionReason::kRejectedInvalid)})
          .empty());
  EXPECT_TRUE(tracker.lockedOut());
  EXPECT_EQ(tracker.lockouts(), 2);
  EXPECT_THROW(GnssLockoutTracker(0), std::invalid_argument);
}
