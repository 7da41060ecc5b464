// index_by_timestamp(): a trajectory as the TUM tools' dictionaries hold it.
#include <gtest/gtest.h>

#include <vector>

#include "stillslam/eval/timestamp_index.hpp"

namespace stillslam {
namespace {

TEST(IndexByTimestamp, SortsAndKeepsTheLastPoseOfADuplicatedStamp) {
  const auto pose_at = [](double x) {
    return SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(x, 0.0, 0.0));
  };
  const Trajectory trajectory{{2.0, pose_at(20.0)},
                              {1.0, pose_at(10.0)},
                              {2.0, pose_at(21.0)},
                              {0.5, pose_at(5.0)},
                              {2.0, pose_at(22.0)}};
  const Trajectory indexed = index_by_timestamp(trajectory);
  ASSERT_EQ(indexed.size(), 3U);
  EXPECT_EQ(indexed[0].timestamp, 0.5);
  EXPECT_EQ(indexed[1].timestamp, 1.0);
  EXPECT_EQ(indexed[2].timestamp, 2.0);
  EXPECT_EQ(indexed[2].pose.translation().x(), 22.0);
}

}  // namespace
}  // namespace stillslam
