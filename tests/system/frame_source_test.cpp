// The playback source (frames released at R x their recorded times on a thread of its own, as a
// live camera would) hands out frames in order, the last one always, and counts every frame the
// consumer was too slow for as dropped. The counts, not the timing, are asserted: a slow
// consumer drops more, a fast one fewer, and either way nothing is lost or repeated.
#include "stillslam/system/frame_source.hpp"
#include "stillslam/io/frame_sequence.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <chrono>
#include <thread>

#include "io/fake_tum_dataset.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

constexpr std::size_t kFrames = 12;

class PlaybackFrameSource : public ::testing::TestWithParam<int> {
 protected:
  static std::vector<test::FakeTumFrame> frames_at_30hz() {
    std::vector<test::FakeTumFrame> frames;
    for (std::size_t i = 0; i < kFrames; ++i) {
      const std::string stamp = fmt::format("{:.6f}", 100.0 + static_cast<double>(i) / 30.0);
      frames.push_back({stamp, stamp});
    }
    return frames;
  }

  test::TempDir dir;
  RgbdDataset dataset = RgbdDataset::open_tum(test::write_fake_tum(dir, frames_at_30hz(), true));
  RgbdImageExpectations expect{test::kFakeWidth, test::kFakeHeight, 5000.0, true};
};

// The parameter is how long the consumer works on each frame (ms).
TEST_P(PlaybackFrameSource, HandsOutFramesInOrderAndCountsEveryOneItDropped) {
  const TumFrameSequence sequence(dataset, expect);
  const auto source = make_playback_source(sequence, {0, kFrames}, 4.0, BadFramePolicy::fail);
  std::vector<std::size_t> received;
  while (const auto frame = source->next()) {
    received.push_back(index_of(*frame));
    std::this_thread::sleep_for(std::chrono::milliseconds(GetParam()));
  }
  ASSERT_FALSE(received.empty());
  for (std::size_t i = 1; i < received.size(); ++i) {
    EXPECT_LT(received[i - 1], received[i]);
  }
  EXPECT_EQ(received.back(), kFrames - 1);
  EXPECT_EQ(received.size() + source->dropped(), kFrames);
}

INSTANTIATE_TEST_SUITE_P(FastAndSlowConsumers, PlaybackFrameSource, ::testing::Values(0, 30),
                         [](const auto& info) { return fmt::format("work{}ms", info.param); });

TEST(PlaybackFrameSourceSetup, RejectsARateThatIsNotPositive) {
  test::TempDir dir;
  const auto dataset =
      RgbdDataset::open_tum(test::write_fake_tum(dir, test::three_fake_frames(), true));
  EXPECT_THAT(
      [&] {
        (void)make_playback_source(TumFrameSequence(dataset, {}), {0, 3}, 0.0,
                                   BadFramePolicy::fail);
      },
      ::testing::ThrowsMessage<Error>(::testing::HasSubstr("--playback-rate must be positive")));
}

}  // namespace
}  // namespace stillslam
