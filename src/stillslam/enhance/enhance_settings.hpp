#pragma once
// Parameters of image enhancement before tracking (issue 12; the enhanced-YOLOv7 paper, seed
// 000, deblurs every frame with DeblurGAN-v2 first). Without trained weights stillslam deblurs
// by the camera's own predicted motion: a blur kernel per tile from the constant-velocity model,
// the exposure time and the depth, then Wiener deconvolution. Only frames that are blurred and
// moving are touched; the defaults' reasons are beside them.
#include <filesystem>
#include <optional>
#include <string_view>

namespace stillslam {

// How frames are deblurred: by the predicted camera motion (no weights needed), or by a learned
// image-to-image model the user has (e.g. a DeblurGAN-v2 export) run by OpenCV dnn.
enum class DeblurMethod { motion, onnx };

[[nodiscard]] inline std::string_view to_string(DeblurMethod method) {
  return method == DeblurMethod::onnx ? "onnx" : "motion";
}

[[nodiscard]] inline std::optional<DeblurMethod> deblur_method_from_string(std::string_view name) {
  if (name == "motion") {
    return DeblurMethod::motion;
  }
  if (name == "onnx") {
    return DeblurMethod::onnx;
  }
  return std::nullopt;
}

// Enhance.model*: a learned deblurring model, ONNX, one image in, one image of the same size out
// (NCHW, 3 channels). The defaults are DeblurGAN-v2's: RGB input scaled to [-1, 1]
// (pixel / 127.5 - 1) and output in the same range, sizes multiples of 32.
struct LearnedDeblurSettings {
  std::filesystem::path model;       // Enhance.model: the .onnx file
  bool rgb = true;                   // Enhance.modelRgb: 1 = RGB channel order in, 0 = BGR
  double input_scale = 1.0 / 127.5;  // Enhance.modelInputScale: input = pixel * scale + offset
  double input_offset = -1.0;        // Enhance.modelInputOffset; output is mapped back the same way
  // Enhance.modelTile: images are run in tiles of at most this many pixels a side (0 = whole),
  // which bounds memory and time for large images; each tile reaches modelTileOverlap pixels
  // into its neighbours, and only its core is kept, so a convolutional model whose receptive
  // field fits the overlap gives the same pixels as a whole-image run.
  int tile_px = 256;
  int tile_overlap_px = 32;  // Enhance.modelTileOverlap
  int size_multiple = 32;    // Enhance.modelSizeMultiple: inputs padded (mirrored) to this
};

struct BlurMeasureSettings {
  // Crete-Roffet et al. (2007), "The blur effect": the re-blurring low-pass filter's length.
  // Their paper's 9 px, for images of a few hundred pixels across like ours.
  int low_pass_length = 9;
};

// When the predicted velocity may draw a blur kernel (enhance/motion_trust): both frames it
// comes from kept at least min_inlier_share of the median inliers of the last `history`
// tracked frames. A pose's noise grows as 1/sqrt(inliers), so at half the usual support it is
// ~1.4x noisier, and the velocity, a difference of two poses, more; past that a kernel is more
// likely wrong than right. 0 trusts every prediction.
struct MotionTrustSettings {
  double min_inlier_share = 0.5;  // Enhance.minInlierShare
  int history = 30;               // Enhance.inlierHistory: frames, one second at 30 Hz
};

// Enhance.refineKernel's two steps: the streak each tile shows (enhance/cepstral_streak) and
// the velocity refitted to them (enhance/streak_velocity).
struct StreakSearchSettings {
  // Directions searched either side of the predicted one. On the oracle's blurred copies
  // (bench/deblur_oracle, Bonn crowd and 7-Scenes redkitchen at 40 ms) the prediction's
  // direction was off by a median 28 and 18 degrees, so every direction is searched; a wrong
  // streak is caught by the velocity refit's residuals.
  double angle_window_deg = 90.0;
  // Lengths searched, relative to the predicted one (off by a median 1.8 px on those copies,
  // where the streaks were 2-16 px).
  double min_length_ratio = 1.0 / 3.0;
  double max_length_ratio = 3.0;
  // Below 3 px the dip merges with the peak the scene's own spectrum makes at the origin.
  double min_length_px = 3.0;
  double max_length_px = 31.0;  // DeblurSettings::max_kernel_px
  // How far below its ring's median the dip must lie, in robust standard deviations of the
  // ring (1.4826 x MAD). The deepest dip of a sharp Bonn tile was 4.5 or less in 90 % of
  // tiles; on the blurred copies the matches after deblurring were the same from 4.5 to 5 and
  // fell at 6.5 (fewer frames refitted) and, on 7-Scenes, at 4 (wrong streaks).
  double min_dip_sigmas = 5.0;
};

struct StreakVelocitySettings {
  // Streaks the refit needs after outliers are dropped: with 3 the six equations overdetermine
  // the rotation's three unknowns, so one wrong streak shows in the residuals.
  int min_streaks = 3;
  // A streak farther than this (pixels) from the refitted velocity's is an outlier: the
  // cepstral estimates are good to a third of a pixel (median, on the oracle's blurred copies).
  double max_residual_px = 1.5;
};

struct DeblurSettings {
  bool enabled = false;  // Enhance.enabled: off until measured on the user's camera
  DeblurMethod method = DeblurMethod::motion;  // Enhance.method: motion or onnx
  // Enhance.blurThreshold: a frame is deblurred only when its blur measure (0 sharp ... 1 flat)
  // reaches this and its predicted kernel is long enough (below).
  double blur_threshold = 0.45;
  // Enhance.exposureMs: the shutter time. Kinect v1 / Xtion colour cameras expose for up to
  // 30 ms indoors under auto exposure; 20 ms is a middle value. Set it from the camera.
  double exposure_ms = 20.0;
  // Enhance.minKernelPx: a predicted blur shorter than this (pixels) is left alone: features
  // and detection survive a pixel or two, and a short kernel's deconvolution only adds noise.
  double min_kernel_px = 2.0;
  // A kernel longer than this is clipped: past it the constant-velocity prediction is not to be
  // trusted (a jerk, a lost frame), and deconvolution of long kernels rings.
  double max_kernel_px = 31.0;
  // Enhance.noiseToSignal: the Wiener filter's 1/SNR. 8-bit images carry about 1 % noise;
  // higher values ring less and sharpen less.
  double noise_to_signal = 0.01;
  // Enhance.tiles: the image is deblurred in tiles_x x tiles_y overlapping tiles, each with
  // its own kernel from its own depth, since rotation and parallax blur each part differently.
  int tiles_x = 4;
  int tiles_y = 3;
  // Depth assumed where a tile has none (and for cameras without depth), metres: indoor scenes
  // are mostly 1-4 m away.
  double fallback_depth_m = 2.0;
  // Samples of the camera path across the exposure when drawing a kernel.
  int kernel_samples = 32;
  // Enhance.refineKernel: 1 = the predicted kernels only say where to look: the straight
  // streaks the tiles themselves show (enhance/cepstral_streak) refit the velocity's rotation
  // (enhance/streak_velocity), which then draws every tile's kernel; a frame whose streaks do
  // not agree on one is left as it is.
  bool refine_kernel = false;
  StreakSearchSettings streak;  // Enhance.refineMinDip: streak.min_dip_sigmas
  StreakVelocitySettings streak_velocity;
  BlurMeasureSettings blur_measure;
  MotionTrustSettings trust;
  LearnedDeblurSettings learned;
};

}  // namespace stillslam
