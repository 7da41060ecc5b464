// The prefetcher delivers frames in order, stops cleanly and rethrows errors at their frame.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>

#include "fake_tum_dataset.hpp"
#include "stillslam/io/frame_prefetcher.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

using ::testing::HasSubstr;

RgbdFrame numbered_frame(std::size_t index) {
  RgbdFrame frame;
  frame.index = index;
  frame.timestamp = static_cast<double>(index) / 30.0;
  return frame;
}

class FramePrefetcherDepth : public ::testing::TestWithParam<std::size_t> {};

TEST_P(FramePrefetcherDepth, DeliversEveryFrameOfTheRangeInOrder) {
  FramePrefetcher prefetcher(numbered_frame, 5, 42, GetParam());
  for (std::size_t expected = 5; expected < 42; ++expected) {
    const auto frame = prefetcher.next();
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(index_of(*frame), expected);
  }
  EXPECT_FALSE(prefetcher.next().has_value());
  EXPECT_FALSE(prefetcher.next().has_value());  // the end stays the end
}

TEST_P(FramePrefetcherDepth, RethrowsTheLoadErrorAtTheFailingFrameAfterEarlierFrames) {
  const auto load = [](std::size_t index) {
    if (index == 7) {
      throw Error("frame7.png", "cannot be decoded as an image");
    }
    return numbered_frame(index);
  };
  FramePrefetcher prefetcher(load, 3, 20, GetParam());
  for (std::size_t expected = 3; expected < 7; ++expected) {
    const auto frame = prefetcher.next();
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(index_of(*frame), expected);
  }
  EXPECT_THAT([&] { (void)prefetcher.next(); },
              ::testing::ThrowsMessage<Error>(HasSubstr("frame7.png: cannot be decoded")));
  EXPECT_FALSE(prefetcher.next().has_value());  // the sequence ended with the error
}

TEST_P(FramePrefetcherDepth, EmptyRangeGivesNothing) {
  FramePrefetcher prefetcher(numbered_frame, 4, 4, GetParam());
  EXPECT_FALSE(prefetcher.next().has_value());
}

INSTANTIATE_TEST_SUITE_P(InlineAndBackground, FramePrefetcherDepth, ::testing::Values(0U, 1U, 4U),
                         [](const auto& info) { return "prefetch" + std::to_string(info.param); });

TEST(FramePrefetcher, NeverLoadsMoreThanTheBoundAhead) {
  // With a bound of 2 and nothing consumed, the worker may start frames 0 and 1 only; each
  // frame handed out frees one slot, so exactly one more load can start.
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t started = 0;
  const auto load = [&](std::size_t index) {
    std::scoped_lock lock(mutex);
    ++started;
    changed.notify_all();
    return numbered_frame(index);
  };
  FramePrefetcher prefetcher(load, 0, 100, 2);
  {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return started >= 2; });
    EXPECT_EQ(started, 2U);
  }
  ASSERT_EQ(index_of(*prefetcher.next()), 0U);
  {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return started >= 3; });
    EXPECT_EQ(started, 3U);
  }
}

TEST(FramePrefetcher, EarlyDestructionStopsTheWorkerWithFramesPending) {
  std::atomic<std::size_t> loads{0};
  {
    FramePrefetcher prefetcher(
        [&loads](std::size_t index) {
          ++loads;
          return numbered_frame(index);
        },
        0, 1000000, 3);
    ASSERT_TRUE(prefetcher.next().has_value());
  }  // destroyed with the worker blocked on a full queue: must return, not hang
  EXPECT_LT(loads.load(), 10U);
}

TEST(FramePrefetcher, WalksARealDatasetAndRejectsARangeOutsideIt) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), true);
  const auto dataset = RgbdDataset::open_tum(root);
  const RgbdImageExpectations expect{test::kFakeWidth, test::kFakeHeight, 5000.0, true};
  const TumFrameSequence sequence(dataset, expect);
  FramePrefetcher prefetcher(sequence, 1, 3, 2, BadFramePolicy::fail);
  const auto first = prefetcher.next();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(index_of(*first), 1U);
  EXPECT_EQ(std::get<RgbdFrame>(*first).colour.type(), CV_8UC3);
  EXPECT_EQ(index_of(*prefetcher.next()), 2U);
  EXPECT_FALSE(prefetcher.next().has_value());
  EXPECT_THAT([&] { FramePrefetcher outside(sequence, 0, 4, 2, BadFramePolicy::fail); },
              ::testing::ThrowsMessage<Error>(HasSubstr("frame range [0, 4) is outside the 3")));
}

// Three fake frames, the depth image of frame 1 garbage.
class FramePrefetcherBadDepth : public ::testing::Test {
 protected:
  void SetUp() override { test::write_file(dataset.record(1).depth_path, "garbage"); }

  test::TempDir dir;
  RgbdDataset dataset =
      RgbdDataset::open_tum(test::write_fake_tum(dir, test::three_fake_frames(), true));
  RgbdImageExpectations expect{test::kFakeWidth, test::kFakeHeight, 5000.0, true};
  TumFrameSequence sequence{dataset, expect};
};

TEST_F(FramePrefetcherBadDepth, ImageErrorSurfacesAtItsFrame) {
  FramePrefetcher prefetcher(sequence, 0, 3, 4, BadFramePolicy::fail);
  EXPECT_EQ(index_of(*prefetcher.next()), 0U);
  EXPECT_THAT([&] { (void)prefetcher.next(); },
              ::testing::ThrowsMessage<Error>(
                  HasSubstr(dataset.record(1).depth_path.string() + ": cannot be decoded")));
}

TEST_F(FramePrefetcherBadDepth, SkipPolicyHandsOutTheBadFrameAndGoesOn) {
  FramePrefetcher prefetcher(sequence, 0, 3, 4, BadFramePolicy::skip);
  EXPECT_TRUE(std::holds_alternative<RgbdFrame>(*prefetcher.next()));
  const auto bad = prefetcher.next();
  ASSERT_TRUE(bad.has_value());
  ASSERT_TRUE(std::holds_alternative<BadFrame>(*bad));
  const auto& skipped = std::get<BadFrame>(*bad);
  EXPECT_EQ(skipped.index, 1U);
  EXPECT_EQ(skipped.timestamp, dataset.record(1).timestamp);
  EXPECT_EQ(skipped.file, dataset.record(1).depth_path);
  EXPECT_THAT(skipped.problem, HasSubstr("cannot be decoded"));
  const auto last = prefetcher.next();
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(std::get<RgbdFrame>(*last).index, 2U);
  EXPECT_FALSE(prefetcher.next().has_value());
}

}  // namespace
}  // namespace stillslam
