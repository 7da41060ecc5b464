#include "stillslam/semantics/vectorised_sigmoid.hpp"

#include <immintrin.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include <opencv2/dnn.hpp>
#include <opencv2/dnn/layer.details.hpp>

namespace stillslam {
namespace {

// exp(x) for eight floats: x = n ln2 + r with |r| <= ln2 / 2, e^r by the degree-6 minimax
// polynomial of the Cephes library's expf, 2^n put into the exponent bits. The input is clamped
// to [-87, 88], where 2^n and the result stay normal floats: the sigmoid of anything beyond
// differs from 0 or 1 by less than 1e-37.
__attribute__((target("avx2,fma"))) __m256 exp8(__m256 x) {
  x = _mm256_min_ps(_mm256_max_ps(x, _mm256_set1_ps(-87.0f)), _mm256_set1_ps(88.0f));
  const __m256 n = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)),
                                   _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  // ln 2 in two parts, so n * ln2 is exact to float precision.
  __m256 r = _mm256_fnmadd_ps(n, _mm256_set1_ps(0.693359375f), x);
  r = _mm256_fnmadd_ps(n, _mm256_set1_ps(-2.12194440e-4f), r);
  __m256 p = _mm256_set1_ps(1.9875691500e-4f);
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.3981999507e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(8.3334519073e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(4.1665795894e-2f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.6666665459e-1f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(5.0000001201e-1f));
  p = _mm256_fmadd_ps(p, _mm256_mul_ps(r, r), _mm256_add_ps(r, _mm256_set1_ps(1.0f)));
  const __m256i exponent =
      _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
  return _mm256_mul_ps(p, _mm256_castsi256_ps(exponent));
}

__attribute__((target("avx2,fma"))) void sigmoid(const float* in, float* out, std::size_t count) {
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 sign = _mm256_set1_ps(-0.0f);
  std::size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    const __m256 negated = _mm256_xor_ps(_mm256_loadu_ps(in + i), sign);
    _mm256_storeu_ps(out + i, _mm256_div_ps(one, _mm256_add_ps(one, exp8(negated))));
  }
  for (; i < count; ++i) {
    out[i] = 1.0f / (1.0f + std::exp(-in[i]));
  }
}

class VectorisedSigmoidLayer final : public cv::dnn::Layer {
 public:
  explicit VectorisedSigmoidLayer(const cv::dnn::LayerParams& params) { setParamsFrom(params); }

  static cv::Ptr<cv::dnn::Layer> create(cv::dnn::LayerParams& params) {
    return cv::makePtr<VectorisedSigmoidLayer>(params);
  }

  bool getMemoryShapes(const std::vector<cv::dnn::MatShape>& inputs, int /*outputs_wanted*/,
                       std::vector<cv::dnn::MatShape>& outputs,
                       std::vector<cv::dnn::MatShape>& /*internals*/) const override {
    outputs.assign(1, inputs.at(0));
    return false;  // a separate output blob: the input may feed other layers (SiLU's Mul)
  }

  void forward(cv::InputArrayOfArrays inputs_array, cv::OutputArrayOfArrays outputs_array,
               cv::OutputArrayOfArrays /*internals*/) override {
    std::vector<cv::Mat> inputs;
    std::vector<cv::Mat> outputs;
    inputs_array.getMatVector(inputs);
    outputs_array.getMatVector(outputs);
    const cv::Mat& x = inputs.at(0);
    cv::Mat& y = outputs.at(0);
    CV_Assert(x.type() == CV_32F && y.type() == CV_32F && x.isContinuous() && y.isContinuous() &&
              x.total() == y.total());
    sigmoid(x.ptr<float>(), y.ptr<float>(), x.total());
  }
};

}  // namespace

bool register_vectorised_sigmoid() {
  static const bool in_use = [] {
    if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
      return false;
    }
    cv::dnn::LayerFactory::registerLayer("Sigmoid", VectorisedSigmoidLayer::create);
    return true;
  }();
  return in_use;
}

}  // namespace stillslam
