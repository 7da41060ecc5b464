#include "stillslam/semantics/vectorised_sigmoid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/dnn.hpp>
#include <opencv2/dnn/all_layers.hpp>

namespace stillslam {
namespace {

// A network of one "Sigmoid" layer, built after the registration as an imported model would be.
cv::dnn::Net sigmoid_net() {
  cv::dnn::Net net;
  cv::dnn::LayerParams params;
  net.addLayerToPrev("sigmoid", "Sigmoid", params);
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

TEST(VectorisedSigmoid, ReplacesTheBuiltInLayerWhereTheCpuHasAvx2) {
  if (!register_vectorised_sigmoid()) {
    GTEST_SKIP() << "this CPU lacks AVX2 or FMA: OpenCV's own Sigmoid layer stays in use";
  }
  cv::dnn::Net net = sigmoid_net();
  net.setInput(cv::Mat(std::vector<int>{1, 1, 2, 3}, CV_32F, cv::Scalar(0.5)));
  net.forward();
  // OpenCV's own Sigmoid is an ActivationLayer (fusable into a convolution); this one is not.
  const cv::Ptr<cv::dnn::Layer> layer = net.getLayer(net.getLayerId("sigmoid"));
  EXPECT_TRUE(layer.dynamicCast<cv::dnn::ActivationLayer>().empty());
}

TEST(VectorisedSigmoid, MatchesTheLogisticFunctionToSinglePrecision) {
  register_vectorised_sigmoid();
  cv::dnn::Net net = sigmoid_net();
  // 1 x 3 x 41 x 61: an odd count, so the scalar tail after the 8-wide loop runs too.
  cv::Mat blob(std::vector<int>{1, 3, 41, 61}, CV_32F);
  float* values = blob.ptr<float>();
  const int count = static_cast<int>(blob.total());
  for (int i = 0; i < count; ++i) {
    values[i] = -40.0f + 80.0f * static_cast<float>(i) / static_cast<float>(count - 1);
  }
  values[0] = -200.0f;  // exp(200) overflows a float: the result must still be 0, not NaN
  values[1] = 200.0f;
  net.setInput(blob);
  const cv::Mat out = net.forward();
  ASSERT_EQ(out.total(), blob.total());
  const float* result = out.ptr<float>();
  double worst = 0.0;
  for (int i = 0; i < count; ++i) {
    const double expected = 1.0 / (1.0 + std::exp(-static_cast<double>(values[i])));
    ASSERT_TRUE(std::isfinite(result[i])) << "x = " << values[i];
    worst = std::max(worst, std::abs(result[i] - expected));
  }
  EXPECT_LE(worst, 2e-7) << "largest error against the double-precision logistic";
  EXPECT_LE(result[0], 1e-30f);
  EXPECT_EQ(result[1], 1.0f);
}

}  // namespace
}  // namespace stillslam
