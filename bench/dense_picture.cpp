// A picture of a dense map (dense_map.ply) from a chosen viewpoint, by the splat renderer
// (dense/splat_renderer.hpp): what the README's picture of the Bonn map is made with.
#include <CLI/CLI.hpp>
#include <iostream>

#include "stillslam/dense/point_cloud_ply.hpp"
#include "stillslam/dense/splat_renderer.hpp"
#include "stillslam/util/atomic_file.hpp"

namespace {

Eigen::Vector3d to_vector(const std::vector<double>& xyz) {
  return {xyz.at(0), xyz.at(1), xyz.at(2)};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace stillslam;
  CLI::App app{"dense_picture: render a dense map PLY to a PNG"};
  std::filesystem::path ply;
  std::filesystem::path out;
  int width = 800;
  int height = 600;
  double fov = 70.0;
  double point_size = 0.02;
  std::vector<double> eye;
  std::vector<double> target;
  std::vector<double> up;
  app.add_option("--ply", ply, "dense_map.ply of a run")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "PNG to write")->required();
  app.add_option("--width", width, "picture width (px)")->check(CLI::PositiveNumber);
  app.add_option("--height", height, "picture height (px)")->check(CLI::PositiveNumber);
  app.add_option("--fov", fov, "horizontal field of view (degrees)")->check(CLI::Range(1.0, 170.0));
  app.add_option("--point-size", point_size, "splat edge (m), the map's voxel size by default")
      ->check(CLI::PositiveNumber);
  app.add_option("--eye", eye, "viewpoint x y z in the map's frame (default: behind and above)")
      ->expected(3);
  app.add_option("--target", target, "point looked at (default: the map's median point)")
      ->expected(3);
  app.add_option("--up", up, "up direction (default 0 -1 0: the first keyframe's up)")->expected(3);
  CLI11_PARSE(app, argc, argv);
  try {
    const SurfaceCloud cloud = read_ply(ply);
    SplatView view = overview(cloud, {width, height});
    view.horizontal_fov_deg = fov;
    if (!eye.empty()) {
      view.eye = to_vector(eye);
    }
    if (!target.empty()) {
      view.target = to_vector(target);
    }
    if (!up.empty()) {
      view.up = to_vector(up);
    }
    write_png_atomically(out, render_splats(cloud, view, point_size));
    std::cout << "eye " << view.eye.transpose() << "  target " << view.target.transpose() << '\n';
  } catch (const std::exception& error) {
    std::cerr << "dense_picture: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
