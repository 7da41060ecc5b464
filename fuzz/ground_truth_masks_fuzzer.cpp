// dynaug's masks.txt (the list of ground-truth dynamic masks) through GroundTruthMasks::find().
#include "fuzz_input.hpp"
#include "stillslam/io/ground_truth_masks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stillslam;
  fuzz::write_input("masks/masks.txt", fuzz::as_text(data, size));
  fuzz::expect_error_or_success(
      [&] { (void)GroundTruthMasks::find(fuzz::work_folder() / "masks"); });
  return 0;
}
