#pragma once
// A Sigmoid layer for cv::dnn that computes 1 / (1 + exp(-x)) eight floats at a time (AVX2 + FMA).
//
// Why: OpenCV 4.6's own Sigmoid layer calls the scalar expf once per element, and the YOLOX
// detectors apply SiLU (Sigmoid, then Mul) after nearly every convolution: `perf` put expf at
// 20 % of yolox_nano's forward time on one thread. The README has the measured times.
namespace stillslam {

// Registers the layer for the type "Sigmoid" in cv::dnn's layer factory, in place of the built-in
// one, once per process (later calls do nothing), when the CPU has AVX2 and FMA; without them
// OpenCV's layer stays. Every network read afterwards uses it; read_cpu_net()
// (semantics/dnn_net.hpp) calls this before it reads a model. Returns whether it is in use.
bool register_vectorised_sigmoid();

}  // namespace stillslam
