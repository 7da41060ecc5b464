// `--set Key=Value` overrides through apply_overrides(): one override a line, on the defaults.
#include <vector>

#include "fuzz_input.hpp"
#include "stillslam/settings/settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stillslam;
  std::vector<std::string> key_values;
  std::string_view text = fuzz::as_text(data, size);
  while (!text.empty()) {
    const auto end = text.find('\n');
    key_values.emplace_back(text.substr(0, end));
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
  }
  Settings settings;
  fuzz::expect_error_or_success([&] {
    apply_overrides(settings, key_values);
    (void)describe(settings);
  });
  return 0;
}
