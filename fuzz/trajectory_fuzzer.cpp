// TUM trajectory / ground-truth files (groundtruth.txt, trajectory.txt) through
// read_tum_trajectory().
#include "fuzz_input.hpp"
#include "stillslam/io/trajectory_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stillslam;
  const auto file = fuzz::write_input("trajectory.txt", fuzz::as_text(data, size));
  fuzz::expect_error_or_success([&] { (void)read_tum_trajectory(file); });
  return 0;
}
