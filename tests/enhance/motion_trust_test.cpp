// MotionTrust: a deblurring kernel is drawn from the predicted velocity only while the two
// frames it comes from were tracked with a usual share of inliers.
#include "stillslam/enhance/motion_trust.hpp"

#include <gtest/gtest.h>

namespace stillslam {
namespace {

TEST(MotionTrust, TrustsTwoWellTrackedFramesAndNotOneWeakOne) {
  MotionTrust trust(MotionTrustSettings{0.5, 30});
  trust.observe(300);
  EXPECT_FALSE(trust.trusted()) << "one tracked frame gives no velocity";
  for (int k = 0; k < 20; ++k) {
    trust.observe(300);
  }
  EXPECT_TRUE(trust.trusted());
  trust.observe(149);  // under half the median of 300
  EXPECT_FALSE(trust.trusted());
  trust.observe(300);
  EXPECT_FALSE(trust.trusted()) << "the velocity still spans the weak frame";
  trust.observe(300);
  EXPECT_TRUE(trust.trusted());
  trust.observe(150);  // exactly half: enough
  EXPECT_TRUE(trust.trusted());
}

TEST(MotionTrust, ALostFrameBreaksTheVelocity) {
  MotionTrust trust(MotionTrustSettings{0.5, 30});
  for (int k = 0; k < 5; ++k) {
    trust.observe(200);
  }
  trust.observe(std::nullopt);
  EXPECT_FALSE(trust.trusted());
  trust.observe(200);
  EXPECT_FALSE(trust.trusted());
  trust.observe(200);
  EXPECT_TRUE(trust.trusted());
}

TEST(MotionTrust, TheMedianFollowsTheRecentHistory) {
  MotionTrust trust(MotionTrustSettings{0.5, 10});
  for (int k = 0; k < 50; ++k) {
    trust.observe(400);
  }
  for (int k = 0; k < 10; ++k) {
    trust.observe(100);  // the view changed for good: 100 is the new usual
  }
  EXPECT_TRUE(trust.trusted());
}

TEST(MotionTrust, ZeroShareOrATrackerWithoutInliersAlwaysTrusts) {
  MotionTrust always(MotionTrustSettings{0.0, 30});
  always.observe(1000);
  always.observe(1);
  EXPECT_TRUE(always.trusted());
  MotionTrust no_inliers(MotionTrustSettings{0.5, 30});
  no_inliers.observe(std::nullopt);
  EXPECT_TRUE(no_inliers.trusted());
}

}  // namespace
}  // namespace stillslam
