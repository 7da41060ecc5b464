// ORB-SLAM2 / ORB-SLAM3 settings files (OpenCV FileStorage YAML) through load_settings().
#include "fuzz_input.hpp"
#include "stillslam/settings/settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stillslam;
  const auto file = fuzz::write_input("settings.yaml", fuzz::as_text(data, size));
  fuzz::expect_error_or_success([&] { (void)load_settings(file); });
  return 0;
}
