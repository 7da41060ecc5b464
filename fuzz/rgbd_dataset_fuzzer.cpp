// A TUM-layout folder through RgbdDataset::open_tum(): the input is its associations.txt, or
// (first byte odd) both its rgb.txt and depth.txt, which are then associated by timestamp. The
// folder holds rgb/1.png and depth/1.png, so a list naming them gets past the "no image exists"
// check.
#include "fuzz_input.hpp"
#include "stillslam/io/rgbd_dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stillslam;
  if (size == 0) {
    return 0;
  }
  static const bool images_ready = [] {
    fuzz::write_input("tum/rgb/1.png", "");
    fuzz::write_input("tum/depth/1.png", "");
    return true;
  }();
  (void)images_ready;
  const auto folder = fuzz::work_folder() / "tum";
  const auto text = fuzz::as_text(data + 1, size - 1);
  std::filesystem::remove(folder / "associations.txt");
  if (data[0] % 2 == 0) {
    fuzz::write_input("tum/associations.txt", text);
  } else {
    fuzz::write_input("tum/rgb.txt", text);
    fuzz::write_input("tum/depth.txt", text);
  }
  fuzz::expect_error_or_success([&] { (void)RgbdDataset::open_tum(folder); });
  return 0;
}
