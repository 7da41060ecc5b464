#include "stillslam/synth/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "stillslam/camera/depth_noise.hpp"
#include "stillslam/synth/random.hpp"

namespace stillslam::synth {
namespace {

// A solid as this frame's rays see it: everything a ray needs in the solid's own frame.
struct SolidView {
  const Solid* solid = nullptr;
  // Local ray direction for normalised image coordinates (a, b): ray_matrix * (a, b, 1). The
  // camera-frame direction has z = 1, so the ray parameter is the camera-frame depth.
  Eigen::Matrix3d ray_matrix;
  Eigen::Vector3d origin;  // camera centre
  Eigen::Vector3d light;   // light position
  // Conservative screen bounds in pixels (the projection of the solid's bounding box).
  double min_u = -std::numeric_limits<double>::infinity();
  double max_u = std::numeric_limits<double>::infinity();
  double min_v = -std::numeric_limits<double>::infinity();
  double max_v = std::numeric_limits<double>::infinity();
};

struct Sample {
  double depth = 0.0;  // camera-frame z
  int id = -1;         // view index * 8 + face, to find where the visible surface changes
  bool dynamic = false;
  double cosine = 0.0;  // |cos| between the view ray and the surface normal
  Eigen::Vector3f colour = Eigen::Vector3f::Zero();  // BGR 0..255
};

std::array<Eigen::Vector3d, 8> bounding_corners(const Solid& solid) {
  Eigen::Vector3d low;
  Eigen::Vector3d high;
  if (solid.kind == SolidKind::cylinder) {
    const double r = solid.cylinder.radius();
    low = {-r, -r, 0.0};
    high = {r, r, solid.cylinder.height()};
  } else {
    low = -solid.box.half_extents();
    high = solid.box.half_extents();
  }
  std::array<Eigen::Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    corners[static_cast<std::size_t>(i)] = {(i & 1) != 0 ? high.x() : low.x(),
                                            (i & 2) != 0 ? high.y() : low.y(),
                                            (i & 4) != 0 ? high.z() : low.z()};
  }
  return corners;
}

class FrameTracer {
 public:
  FrameTracer(const Scene& scene, const SynthSettings& settings, const ShadingSettings& shading,
              const SE3& T_world_camera, double time)
      : scene_(scene), settings_(settings), shading_(shading) {
    const SE3 T_camera_world = T_world_camera.inverse();
    const Eigen::Matrix3d R_world_camera = T_world_camera.rotation_matrix();
    for (const Solid& solid : scene.solids()) {
      const SE3 T_world_object = solid.motion.pose_at(time);
      const SE3 T_object_world = T_world_object.inverse();
      SolidView view;
      view.solid = &solid;
      view.ray_matrix = T_object_world.rotation_matrix() * R_world_camera;
      view.origin = T_object_world * T_world_camera.translation();
      view.light = T_object_world * scene.light_position();
      if (solid.kind != SolidKind::room) {
        bound_on_screen(view, T_camera_world * T_world_object);
      }
      views_.push_back(view);
    }
  }

  // Casts the ray through pixel (u, v) (pixel centres at integers); false when nothing is hit.
  bool trace(double u, double v, Sample& sample) const {
    const double a = (u - settings_.cx) / settings_.fx;
    const double b = (v - settings_.cy) / settings_.fy;
    double best_t = std::numeric_limits<double>::infinity();
    int best_view = -1;
    int best_face = -1;
    Eigen::Vector3d best_direction;
    for (std::size_t index = 0; index < views_.size(); ++index) {
      const SolidView& view = views_[index];
      if (u < view.min_u || u > view.max_u || v < view.min_v || v > view.max_v) {
        continue;
      }
      const LocalRay ray{view.origin, view.ray_matrix.col(0) * a + view.ray_matrix.col(1) * b +
                                          view.ray_matrix.col(2)};
      FaceHit hit;
      bool found = false;
      switch (view.solid->kind) {
        case SolidKind::room:
          found = view.solid->box.intersect_from_inside(ray, hit) && hit.t < best_t;
          break;
        case SolidKind::box:
          found = view.solid->box.intersect_from_outside(ray, best_t, hit);
          break;
        case SolidKind::cylinder:
          found = view.solid->cylinder.intersect_from_outside(ray, best_t, hit);
          break;
      }
      if (found) {
        best_t = hit.t;
        best_view = static_cast<int>(index);
        best_face = hit.face;
        best_direction = ray.direction;
      }
    }
    if (best_view < 0) {
      return false;
    }
    shade(views_[static_cast<std::size_t>(best_view)], best_face, best_t, best_direction, sample);
    sample.depth = best_t;
    sample.id = best_view * 8 + best_face;
    return true;
  }

 private:
  void bound_on_screen(SolidView& view, const SE3& T_camera_object) const {
    double min_u = std::numeric_limits<double>::infinity();
    double max_u = -min_u;
    double min_v = min_u;
    double max_v = -min_u;
    for (const Eigen::Vector3d& corner : bounding_corners(*view.solid)) {
      const Eigen::Vector3d p = T_camera_object * corner;
      if (p.z() < 1e-3) {
        return;  // the box straddles the camera plane: test every pixel
      }
      const double u = settings_.fx * p.x() / p.z() + settings_.cx;
      const double v = settings_.fy * p.y() / p.z() + settings_.cy;
      min_u = std::min(min_u, u);
      max_u = std::max(max_u, u);
      min_v = std::min(min_v, v);
      max_v = std::max(max_v, v);
    }
    // The projected corners' hull contains the projected solid; one pixel of slack covers the
    // sub-pixel samples.
    view.min_u = min_u - 1.0;
    view.max_u = max_u + 1.0;
    view.min_v = min_v - 1.0;
    view.max_v = max_v + 1.0;
  }

  void shade(const SolidView& view, int face, double t, const Eigen::Vector3d& direction,
             Sample& sample) const {
    const Solid& solid = *view.solid;
    const Eigen::Vector3d point = view.origin + t * direction;
    const SurfacePoint surface =
        solid.kind == SolidKind::cylinder
            ? solid.cylinder.surface_at(face, point)
            : solid.box.surface_at(face, point, solid.kind == SolidKind::room);
    const double normal_dot_direction = surface.normal.dot(direction);
    // Ray differentials (Igehy 1999): moving one pixel changes the direction by dd, and the hit
    // on the plane through `point` by t * (dd - direction * (n . dd) / (n . direction)).
    const auto uv_step = [&](const Eigen::Vector3d& direction_step) {
      const Eigen::Vector3d step =
          t * (direction_step -
               direction * (surface.normal.dot(direction_step) / normal_dot_direction));
      return Eigen::Vector2d(surface.tangent_u.dot(step), surface.tangent_v.dot(step));
    };
    const Eigen::Vector2d step_x = uv_step(view.ray_matrix.col(0) / settings_.fx);
    const Eigen::Vector2d step_y = uv_step(view.ray_matrix.col(1) / settings_.fy);
    const MipmappedTexture& map = scene_.texture(solid.first_texture + face);
    const Eigen::Vector3f texture = settings_.texture_filtering
                                        ? map.sample_anisotropic(surface.uv, step_x, step_y)
                                        : map.sample_squared(surface.uv, 0.0);
    const Eigen::Vector3d to_light = (view.light - point).normalized();
    const auto lambert = static_cast<float>(std::max(0.0, surface.normal.dot(to_light)));
    sample.colour = texture * (shading_.ambient + shading_.diffuse * lambert);
    sample.dynamic = solid.dynamic;
    sample.cosine = std::abs(normal_dot_direction) / direction.norm();
  }

  const Scene& scene_;
  const SynthSettings& settings_;
  const ShadingSettings& shading_;
  std::vector<SolidView> views_;
};

cv::Vec3b to_pixel(const Eigen::Vector3f& colour) {
  return {cv::saturate_cast<std::uint8_t>(colour[0]), cv::saturate_cast<std::uint8_t>(colour[1]),
          cv::saturate_cast<std::uint8_t>(colour[2])};
}

// Kinect-like reading of true depth z: axial Gaussian noise, disparity quantisation, and no
// reading at grazing angles or closer than the sensor's minimum range.
double noisy_depth(double z, double cosine, const DepthNoiseSettings& noise, std::uint64_t key) {
  if (cosine < noise.grazing_cosine) {
    return 0.0;
  }
  RandomStream random(key);
  const double sigma = axial_depth_sigma(z, noise.sigma_base, noise.sigma_quadratic);
  double reading = z + sigma * random.normal();
  if (noise.disparity_step > 0.0 && reading > 0.0) {
    const double disparity = noise.disparity_bf / reading;
    const double quantised = std::round(disparity / noise.disparity_step) * noise.disparity_step;
    reading = quantised > 0.0 ? noise.disparity_bf / quantised : 0.0;
  }
  return reading < noise.min_depth ? 0.0 : reading;
}

}  // namespace

FrameRenderer::FrameRenderer(const Scene& scene, const SynthSettings& settings,
                             ShadingSettings shading)
    : scene_(scene), settings_(settings), shading_(shading) {
  settings_.validate();
}

SynthFrame FrameRenderer::render(const SE3& T_world_camera, double time,
                                 std::uint64_t noise_key) const {
  const int width = settings_.width;
  const int height = settings_.height;
  const FrameTracer tracer(scene_, settings_, shading_, T_world_camera, time);
  SynthFrame frame;
  frame.colour = cv::Mat(height, width, CV_8UC3, cv::Scalar::all(0));
  frame.depth = cv::Mat(height, width, CV_16UC1, cv::Scalar::all(0));
  frame.mask = cv::Mat(height, width, CV_8UC1, cv::Scalar::all(0));
  cv::Mat ids(height, width, CV_32SC1, cv::Scalar::all(-1));
  const double max_stored = settings_.max_depth;

  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    for (int v = rows.begin(); v != rows.end(); ++v) {
      auto* colour_row = frame.colour.ptr<cv::Vec3b>(v);
      auto* depth_row = frame.depth.ptr<std::uint16_t>(v);
      auto* mask_row = frame.mask.ptr<std::uint8_t>(v);
      auto* id_row = ids.ptr<std::int32_t>(v);
      for (int u = 0; u < width; ++u) {
        Sample sample;
        if (!tracer.trace(u, v, sample)) {
          continue;
        }
        colour_row[u] = to_pixel(sample.colour);
        id_row[u] = sample.id;
        mask_row[u] = sample.dynamic ? 255 : 0;
        double z = sample.depth;
        if (settings_.depth_noise.enabled) {
          z = noisy_depth(z, sample.cosine, settings_.depth_noise,
                          derive_key(noise_key, static_cast<std::uint64_t>(v) * width + u));
        }
        if (z > 0.0 && z <= max_stored) {
          depth_row[u] = static_cast<std::uint16_t>(std::lround(z * settings_.depth_factor));
        }
      }
    }
  });

  if (settings_.edge_supersampling) {
    // Where a neighbour sees another surface (an occlusion or crease edge), average a 2x2 grid
    // of sub-pixel colour samples; depth and mask stay those of the pixel centre.
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
      for (int v = rows.begin(); v != rows.end(); ++v) {
        const auto* id_row = ids.ptr<std::int32_t>(v);
        auto* colour_row = frame.colour.ptr<cv::Vec3b>(v);
        for (int u = 0; u < width; ++u) {
          const std::int32_t id = id_row[u];
          const bool edge = (u > 0 && id_row[u - 1] != id) ||
                            (u + 1 < width && id_row[u + 1] != id) ||
                            (v > 0 && ids.ptr<std::int32_t>(v - 1)[u] != id) ||
                            (v + 1 < height && ids.ptr<std::int32_t>(v + 1)[u] != id);
          if (!edge) {
            continue;
          }
          Eigen::Vector3f sum = Eigen::Vector3f::Zero();
          for (const double du : {-0.25, 0.25}) {
            for (const double dv : {-0.25, 0.25}) {
              Sample sample;
              if (tracer.trace(u + du, v + dv, sample)) {
                sum += sample.colour;
              }
            }
          }
          colour_row[u] = to_pixel(0.25F * sum);
        }
      }
    });
  }
  return frame;
}

}  // namespace stillslam::synth
