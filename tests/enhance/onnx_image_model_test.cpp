// The learned image-to-image backend on small ONNX graphs the test writes itself with
// python3-onnx (no trained deblurring weights exist here): an identity, a fixed sharpening
// kernel, and a graph whose output is not its input's shape.
#include "stillslam/enhance/onnx_image_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgproc.hpp>
#include <string>

#include "enhance/test_images.hpp"
#include "stillslam/enhance/frame_enhancer.hpp"
#include "stillslam/util/error.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

// Writes identity.onnx, sharpen.onnx (a 3x3 kernel per channel, zero padding) and shrink.onnx
// (stride 2: half the size out) with dynamic height and width.
constexpr const char* kWriteGraphs = R"(
import sys
import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

def save(name, nodes, initializers=()):
    image = helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, "H", "W"])
    out = helper.make_tensor_value_info("out", TensorProto.FLOAT, [1, 3, None, None])
    graph = helper.make_graph(nodes, name, [image], [out], list(initializers))
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)])
    onnx.checker.check_model(model)
    onnx.save(model, sys.argv[1] + "/" + name + ".onnx")

sharpen = np.array([[0, -1, 0], [-1, 5, -1], [0, -1, 0]], dtype=np.float32)
weights = numpy_helper.from_array(np.stack([sharpen[None]] * 3), "weights")
save("identity", [helper.make_node("Identity", ["image"], ["out"])])
save("sharpen", [helper.make_node("Conv", ["image", "weights"], ["out"], group=3,
                                  kernel_shape=[3, 3], pads=[1, 1, 1, 1])], [weights])
save("shrink", [helper.make_node("Conv", ["image", "weights"], ["out"], group=3,
                                 kernel_shape=[3, 3], pads=[1, 1, 1, 1], strides=[2, 2])],
     [weights])
)";

const cv::Matx33f kSharpen(0, -1, 0, -1, 5, -1, 0, -1, 0);

class OnnxImageModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Debian's python3-onnx is for the system python; a python first on PATH may lack it.
    for (const std::string python : {"/usr/bin/python3", "python3"}) {
      if (test::run_command(python + " -c 'import onnx, numpy'").exit_code == 0) {
        std::ofstream(dir_ / "graphs.py") << kWriteGraphs;
        const auto made =
            test::run_command(python + " " + test::quoted((dir_ / "graphs.py").string()) + " " +
                              test::quoted(dir_.path().string()));
        ASSERT_EQ(made.exit_code, 0) << made.output;
        return;
      }
    }
    GTEST_SKIP() << "skipped: needs python3 with onnx and numpy (Debian: python3-onnx)";
  }

  LearnedDeblurSettings settings(const std::string& graph) const {
    LearnedDeblurSettings s;
    s.model = dir_ / (graph + ".onnx");
    return s;
  }

  test::TempDir dir_;
};

cv::Mat random_float_image(int width, int height) {
  cv::Mat image(height, width, CV_32FC3);
  cv::RNG rng(20261217);
  rng.fill(image, cv::RNG::UNIFORM, -1.0, 1.0);
  return image;
}

TEST_F(OnnxImageModelTest, IdentityGraphGivesItsInputBack) {
  OnnxImageModel model(settings("identity"));
  const cv::Mat input = random_float_image(45, 37);  // no size multiple: run() does not pad
  EXPECT_LE(cv::norm(model.run(input), input, cv::NORM_INF), 1e-4);
  // apply(): BGR -> RGB, to [-1, 1] and back, tiled: the same pixels.
  const cv::Mat image = test::textured_image(150, 110, 3);
  EXPECT_EQ(cv::norm(model.apply(image), image, cv::NORM_INF), 0.0);
}

TEST_F(OnnxImageModelTest, SharpeningGraphMatchesTheSameKernelInOpenCv) {
  OnnxImageModel model(settings("sharpen"));
  const cv::Mat input = random_float_image(64, 48);
  cv::Mat expected;
  cv::filter2D(input, expected, CV_32F, kSharpen, cv::Point(-1, -1), 0.0, cv::BORDER_CONSTANT);
  EXPECT_LE(cv::norm(model.run(input), expected, cv::NORM_INF), 1e-4);
}

// Tiles reach past their cores by more than the kernel's radius, so the stitched image is the
// whole-image run's, borders included (both are mirrored to the size multiple the same way).
TEST_F(OnnxImageModelTest, TiledRunGivesTheWholeImageRun) {
  auto tiled_settings = settings("sharpen");
  tiled_settings.tile_px = 48;
  tiled_settings.tile_overlap_px = 8;
  tiled_settings.size_multiple = 8;
  auto whole_settings = tiled_settings;
  whole_settings.tile_px = 0;
  OnnxImageModel tiled(tiled_settings);
  OnnxImageModel whole(whole_settings);
  const cv::Mat image = test::textured_image(130, 97, 5);
  const cv::Mat a = tiled.apply(image);
  const cv::Mat b = whole.apply(image);
  ASSERT_EQ(a.size(), image.size());
  // 8-bit results of float sums taken in different orders may round one level apart.
  EXPECT_LE(cv::norm(a, b, cv::NORM_INF), 1.0);
  EXPECT_LT(cv::norm(a, b, cv::NORM_L1) / static_cast<double>(a.total() * 3), 0.01);
  EXPECT_GT(cv::norm(a, image, cv::NORM_INF), 10.0);  // and it did sharpen
}

TEST_F(OnnxImageModelTest, OutputOfAnotherShapeIsAnErrorNamingTheModel) {
  OnnxImageModel model(settings("shrink"));
  EXPECT_THAT(
      [&] { (void)model.apply(test::textured_image(64, 64, 1)); },
      ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("shrink.onnx"), HasSubstr("[1, 3, 32, 32]"),
                                            HasSubstr("[1, 3, 64, 64]"))));
}

TEST_F(OnnxImageModelTest, MissingOrCorruptModelIsAnErrorNamingTheFile) {
  EXPECT_THAT([&] { OnnxImageModel model(settings("absent")); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("absent.onnx"), HasSubstr("does not exist"))));
  std::ofstream(dir_ / "garbage.onnx") << "not a protobuf at all";
  EXPECT_THAT([&] { OnnxImageModel model(settings("garbage")); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("garbage.onnx"), HasSubstr("cannot be read as an ONNX model"))));
  EXPECT_THAT([&] { OnnxImageModel model(LearnedDeblurSettings{}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("needs Enhance.model")));
}

// Enhance.method=onnx: the policy is the motion deblurrer's — blurred frames only.
TEST_F(OnnxImageModelTest, LearnedDeblurrerTouchesOnlyBlurredFrames) {
  DeblurSettings deblur;
  deblur.enabled = true;
  deblur.method = DeblurMethod::onnx;
  deblur.learned = settings("sharpen");
  const PinholeCamera camera(500.0, 500.0, 80.0, 60.0, 160, 120);
  const auto enhancer = make_frame_enhancer(camera, deblur);
  const cv::Mat sharp = test::textured_image(160, 120, 7);
  cv::Mat blurred;
  cv::GaussianBlur(sharp, blurred, cv::Size(0, 0), 4.0);

  const auto left = enhancer->enhance(sharp, cv::Mat(), std::nullopt);
  ASSERT_LT(left.blur.value(), deblur.blur_threshold);
  EXPECT_FALSE(left.enhanced);
  EXPECT_EQ(left.image.data, sharp.data);  // passed through, not copied

  const auto restored = enhancer->enhance(blurred, cv::Mat(), std::nullopt);
  ASSERT_GE(restored.blur.value(), deblur.blur_threshold);
  EXPECT_TRUE(restored.enhanced);
  EXPECT_LT(measure_blur(restored.image, deblur.blur_measure).value(), restored.blur.value());
}

}  // namespace
}  // namespace stillslam
