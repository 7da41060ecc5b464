#include "stillslam/synth/euroc_layout.hpp"

#include <cmath>

#include <fmt/format.h>

namespace stillslam::synth {

std::int64_t euroc_nanoseconds(double timestamp) {
  return std::llround(timestamp * 1e9);
}

std::string euroc_image_list(const std::vector<std::int64_t>& nanoseconds) {
  std::string text = "#timestamp [ns],filename\n";
  for (const std::int64_t stamp : nanoseconds) {
    text += fmt::format("{0},{0}.png\n", stamp);
  }
  return text;
}

std::string euroc_sensor_yaml(const SynthSettings& s, const SE3& body_from_camera,
                              const std::string& comment) {
  const Eigen::Matrix4d t = body_from_camera.matrix();
  std::string data;
  for (int i = 0; i < 16; ++i) {
    data += fmt::format("{}{}", i == 0 ? "" : ", ", t(i / 4, i % 4));
  }
  return fmt::format(
      "# Written by 'stillslam synth' (scenario {}, seed {}): ideal pinhole, rectified pair.\n"
      "sensor_type: camera\n"
      "comment: {}\n"
      "T_BS:\n"
      "  cols: 4\n"
      "  rows: 4\n"
      "  data: [{}]\n"
      "rate_hz: {}\n"
      "resolution: [{}, {}]\n"
      "camera_model: pinhole\n"
      "intrinsics: [{}, {}, {}, {}]\n"
      "distortion_model: radial-tangential\n"
      "distortion_coefficients: [0.0, 0.0, 0.0, 0.0]\n",
      to_string(s.scenario), s.seed, comment, data, s.fps, s.width, s.height, s.fx, s.fy, s.cx,
      s.cy);
}

std::string euroc_ground_truth(const SyntheticSequence& sequence,
                               const std::vector<std::int64_t>& nanoseconds) {
  std::string text =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
      "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
      "b_a_RS_S_z [m s^-2]\n";
  for (std::size_t frame = 0; frame < sequence.size(); ++frame) {
    const SE3 pose = sequence.pose(frame);  // the body is cam0
    Eigen::Quaterniond q = pose.rotation();
    if (q.w() < 0.0) {
      q.coeffs() = -q.coeffs();
    }
    const Eigen::Vector3d& p = pose.translation();
    text += fmt::format("{},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},0,0,0,0,0,0,0,0,0\n",
                        nanoseconds[frame], p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
  }
  return text;
}

std::string stereo_orbslam_settings_yaml(const SynthSettings& s) {
  return fmt::format(
      "%YAML:1.0\n"
      "# Written by 'stillslam synth' (scenario {}, seed {}): a rectified stereo pair, ideal\n"
      "# pinhole, the right camera {} m along x (ORB-SLAM2 stereo settings).\n"
      "Camera.fx: {}\n"
      "Camera.fy: {}\n"
      "Camera.cx: {}\n"
      "Camera.cy: {}\n"
      "Camera.k1: 0.0\n"
      "Camera.k2: 0.0\n"
      "Camera.p1: 0.0\n"
      "Camera.p2: 0.0\n"
      "Camera.width: {}\n"
      "Camera.height: {}\n"
      "Camera.fps: {}\n"
      "Camera.bf: {}\n"
      "Camera.RGB: 1\n"
      "ThDepth: 40.0\n"
      "ORBextractor.nFeatures: 1000\n"
      "ORBextractor.scaleFactor: 1.2\n"
      "ORBextractor.nLevels: 8\n"
      "ORBextractor.iniThFAST: 20\n"
      "ORBextractor.minThFAST: 7\n",
      to_string(s.scenario), s.seed, s.stereo_baseline, s.fx, s.fy, s.cx, s.cy, s.width, s.height,
      s.fps, s.fx * s.stereo_baseline);
}

}  // namespace stillslam::synth
