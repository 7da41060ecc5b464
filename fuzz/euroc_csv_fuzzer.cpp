// EuRoC csv files: the ground truth (state_groundtruth_estimate0/data.csv) through
// read_euroc_ground_truth(), and a camera's data.csv through EurocDataset::open() on a sequence
// whose cam0 and cam1 list the input (one image, data/1.png, exists in both).
#include "fuzz_input.hpp"
#include "stillslam/io/euroc_dataset.hpp"

namespace {

// A pinhole camera with radial-tangential distortion, as in EuRoC's own files.
constexpr std::string_view kSensorYaml = R"(sensor_type: camera
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375]
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stillslam;
  const auto text = fuzz::as_text(data, size);
  const auto csv = fuzz::write_input("ground_truth.csv", text);
  fuzz::expect_error_or_success([&] { (void)read_euroc_ground_truth(csv, SE3()); });

  static const bool sequence_ready = [] {
    for (const char* camera : {"cam0", "cam1"}) {
      const std::filesystem::path folder = std::filesystem::path("euroc/mav0") / camera;
      fuzz::write_input(folder / "sensor.yaml", kSensorYaml);
      fuzz::write_input(folder / "data" / "1.png", "");
    }
    return true;
  }();
  (void)sequence_ready;
  fuzz::write_input("euroc/mav0/cam0/data.csv", text);
  fuzz::write_input("euroc/mav0/cam1/data.csv", text);
  fuzz::expect_error_or_success([&] { (void)EurocDataset::open(fuzz::work_folder() / "euroc"); });
  return 0;
}
