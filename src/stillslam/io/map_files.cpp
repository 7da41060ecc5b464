#include "stillslam/io/map_files.hpp"

#include <fmt/format.h>

#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/json_file.hpp"

namespace stillslam {
namespace {

SE3 pose_from_json(const nlohmann::json& values) {
  const auto v = values.get<std::vector<double>>();
  if (v.size() != 7) {
    throw std::invalid_argument("a pose has 7 numbers: tx ty tz qx qy qz qw");
  }
  return SE3(Eigen::Quaterniond(v[6], v[3], v[4], v[5]), Eigen::Vector3d(v[0], v[1], v[2]));
}

std::string ply_text(const MapView& view) {
  std::string text = fmt::format(
      "ply\nformat ascii 1.0\ncomment stillslam map landmarks, world frame, metres\n"
      "element vertex {}\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
      view.landmarks.size());
  for (const Eigen::Vector3f& p : view.landmarks) {
    text += fmt::format("{} {} {}\n", p.x(), p.y(), p.z());
  }
  return text;
}

}  // namespace

nlohmann::json pose_json(const SE3& pose) {
  const Eigen::Vector3d& t = pose.translation();
  const Eigen::Quaterniond& q = pose.rotation();
  return nlohmann::json::array({t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()});
}

nlohmann::json map_view_json(const MapView& view) {
  nlohmann::json landmarks = nlohmann::json::array();
  for (const Eigen::Vector3f& p : view.landmarks) {
    landmarks.push_back({p.x(), p.y(), p.z()});
  }
  nlohmann::json keyframes = nlohmann::json::array();
  for (const MapViewKeyframe& keyframe : view.keyframes) {
    keyframes.push_back({{"id", keyframe.id},
                         {"timestamp", keyframe.timestamp},
                         {"pose", pose_json(keyframe.pose)}});
  }
  nlohmann::json edges = nlohmann::json::array();
  for (const CovisibilityEdge& edge : view.covisibility) {
    edges.push_back({edge.first, edge.second, edge.weight});
  }
  return {{"landmarks", std::move(landmarks)},
          {"keyframes", std::move(keyframes)},
          {"covisibility", std::move(edges)}};
}

MapView map_view_from_json(const nlohmann::json& json, const std::filesystem::path& source) {
  MapView view;
  try {
    for (const auto& p : json.at("landmarks")) {
      const auto xyz = p.get<std::vector<float>>();
      if (xyz.size() != 3) {
        throw std::invalid_argument("a landmark has 3 coordinates");
      }
      view.landmarks.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    for (const auto& keyframe : json.at("keyframes")) {
      view.keyframes.push_back({keyframe.at("id").get<std::uint64_t>(),
                                keyframe.at("timestamp").get<double>(),
                                pose_from_json(keyframe.at("pose"))});
    }
    for (const auto& edge : json.at("covisibility")) {
      if (edge.size() != 3) {
        throw std::invalid_argument("a covisibility edge is [id, id, weight]");
      }
      view.covisibility.push_back(
          {edge[0].get<std::uint64_t>(), edge[1].get<std::uint64_t>(), edge[2].get<int>()});
    }
  } catch (const nlohmann::json::exception& problem) {
    throw Error(source, std::string("not a stillslam map: ") + problem.what());
  } catch (const std::invalid_argument& problem) {
    throw Error(source, std::string("not a stillslam map: ") + problem.what());
  }
  return view;
}

void write_map_files(const std::filesystem::path& out_dir, const MapView& view) {
  write_file_atomically(out_dir / MapFiles::json, map_view_json(view).dump());
  write_file_atomically(out_dir / MapFiles::ply, ply_text(view));
}

MapView read_map_json(const std::filesystem::path& file) {
  return map_view_from_json(read_json_file(file), file);
}

}  // namespace stillslam
