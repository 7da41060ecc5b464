// TUM text lists (rgb.txt, depth.txt, associations.txt) through read_tum_list() and
// associate_timestamps(). The first byte picks how many values follow each timestamp (1 for
// rgb.txt/depth.txt, 3 for associations.txt).
#include <vector>

#include "fuzz_input.hpp"
#include "stillslam/io/tum_file_list.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stillslam;
  if (size == 0) {
    return 0;
  }
  const std::size_t values = data[0] % 4;
  const auto file = fuzz::write_input("list.txt", fuzz::as_text(data + 1, size - 1));
  fuzz::expect_error_or_success([&] {
    const auto entries = read_tum_list(file, values);
    std::vector<double> stamps;
    for (const auto& entry : entries) {
      stamps.push_back(entry.timestamp);
    }
    // Against itself shifted: every stamp has candidates, the greedy matching is exercised.
    (void)associate_timestamps(stamps, stamps, 0.01, 0.02);
  });
  return 0;
}
