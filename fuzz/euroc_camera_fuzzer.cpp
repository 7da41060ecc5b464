// EuRoC sensor.yaml (ASL camera description) through read_euroc_camera().
#include "fuzz_input.hpp"
#include "stillslam/io/euroc_dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stillslam;
  const auto file = fuzz::write_input("sensor.yaml", fuzz::as_text(data, size));
  fuzz::expect_error_or_success([&] { (void)read_euroc_camera(file); });
  return 0;
}
