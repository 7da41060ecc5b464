// SIGINT/SIGTERM become a stop request instead of ending the process.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "stillslam/util/termination_signals.hpp"

namespace stillslam {
namespace {

bool wait_for_stop(const std::stop_token& token) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!token.stop_requested() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return token.stop_requested();
}

TEST(TerminationSignals, NothingIsRequestedWithoutASignal) {
  const TerminationSignals signals;
  EXPECT_FALSE(signals.stop_token().stop_requested());
  EXPECT_EQ(signals.received(), 0);
}

TEST(TerminationSignals, SigtermToTheProcessRequestsAStopAndTheProcessLivesOn) {
  const TerminationSignals signals;
  ASSERT_EQ(kill(getpid(), SIGTERM), 0);
  ASSERT_TRUE(wait_for_stop(signals.stop_token()));
  EXPECT_EQ(signals.received(), SIGTERM);
}

TEST(TerminationSignals, SigintFromAnotherThreadIsTakenToo) {
  const TerminationSignals signals;
  std::thread([] { kill(getpid(), SIGINT); }).join();
  ASSERT_TRUE(wait_for_stop(signals.stop_token()));
  EXPECT_EQ(signals.received(), SIGINT);
}

}  // namespace
}  // namespace stillslam
