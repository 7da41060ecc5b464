#include "stillslam/features/quadtree_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>

namespace stillslam {

namespace {

struct QuadNode {
  cv::Rect2f box;
  std::vector<std::size_t> members;  // indices into the keypoint list

  // Nodes of one corner, or too small to separate integer pixel positions, stay leaves.
  [[nodiscard]] bool can_split() const {
    return members.size() > 1 && (box.width > 1.0F || box.height > 1.0F);
  }
};

float strongest(const QuadNode& node, const std::vector<cv::KeyPoint>& keypoints) {
  float best = -std::numeric_limits<float>::infinity();
  for (const std::size_t index : node.members) {
    best = std::max(best, keypoints[index].response);
  }
  return best;
}

// Appends the non-empty quadrants of `node` to `out`.
void split_into(const QuadNode& node, const std::vector<cv::KeyPoint>& keypoints,
                std::vector<QuadNode>& out) {
  const float half_w = node.box.width * 0.5F;
  const float half_h = node.box.height * 0.5F;
  const float mid_x = node.box.x + half_w;
  const float mid_y = node.box.y + half_h;
  QuadNode quadrants[4] = {
      {{node.box.x, node.box.y, half_w, half_h}, {}},
      {{mid_x, node.box.y, half_w, half_h}, {}},
      {{node.box.x, mid_y, half_w, half_h}, {}},
      {{mid_x, mid_y, half_w, half_h}, {}},
  };
  for (const std::size_t index : node.members) {
    const cv::Point2f& pt = keypoints[index].pt;
    const int quadrant = (pt.x < mid_x ? 0 : 1) + (pt.y < mid_y ? 0 : 2);
    quadrants[quadrant].members.push_back(index);
  }
  for (QuadNode& quadrant : quadrants) {
    if (!quadrant.members.empty()) {
      out.push_back(std::move(quadrant));
    }
  }
}

}  // namespace

std::vector<cv::KeyPoint> distribute_quadtree(std::vector<cv::KeyPoint> keypoints,
                                              const cv::Rect2f& area, int target) {
  if (target <= 0) {
    return {};
  }
  const std::size_t wanted = static_cast<std::size_t>(target);
  if (keypoints.size() <= wanted) {
    return keypoints;
  }

  // Start from roughly square root nodes side by side, as many as the aspect ratio allows.
  const int root_count =
      std::max(1, static_cast<int>(std::lround(area.width / std::max(area.height, 1.0F))));
  const float root_width = area.width / static_cast<float>(root_count);
  std::vector<QuadNode> nodes(root_count);
  for (int i = 0; i < root_count; ++i) {
    nodes[i].box = {area.x + root_width * static_cast<float>(i), area.y, root_width, area.height};
  }
  for (std::size_t index = 0; index < keypoints.size(); ++index) {
    const float offset = keypoints[index].pt.x - area.x;
    const int root =
        std::clamp(static_cast<int>(std::floor(offset / root_width)), 0, root_count - 1);
    nodes[root].members.push_back(index);
  }
  std::erase_if(nodes, [](const QuadNode& node) { return node.members.empty(); });

  while (nodes.size() < wanted) {
    std::vector<std::size_t> splittable;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (nodes[i].can_split()) {
        splittable.push_back(i);
      }
    }
    if (splittable.empty()) {
      break;
    }
    std::vector<QuadNode> next;
    next.reserve(nodes.size() + 3 * splittable.size());
    if (nodes.size() + 3 * splittable.size() <= wanted) {
      // Even if every split yields four children we stay within the target: split them all.
      for (const QuadNode& node : nodes) {
        if (node.can_split()) {
          split_into(node, keypoints, next);
        } else {
          next.push_back(node);
        }
      }
    } else {
      // Final round: split the most crowded nodes first (the remaining budget goes where corners
      // are densest, as in ORB-SLAM) until the target is met exactly; the split that would
      // overshoot keeps only its strongest quadrants.
      std::stable_sort(splittable.begin(), splittable.end(), [&](std::size_t a, std::size_t b) {
        return nodes[a].members.size() > nodes[b].members.size();
      });
      std::vector<std::vector<QuadNode>> children(nodes.size());
      std::size_t count = nodes.size();
      bool split_any = false;
      for (const std::size_t i : splittable) {
        if (count >= wanted) {
          break;
        }
        std::vector<QuadNode> quadrants;
        split_into(nodes[i], keypoints, quadrants);
        const std::size_t room = wanted - count + 1;  // children this split may add in all
        if (quadrants.size() > room) {
          // The last split would overshoot: keep the quadrants with the strongest corners.
          std::stable_sort(quadrants.begin(), quadrants.end(),
                           [&](const QuadNode& a, const QuadNode& b) {
                             return strongest(a, keypoints) > strongest(b, keypoints);
                           });
          quadrants.resize(room);
        }
        count += quadrants.size() - 1;
        children[i] = std::move(quadrants);
        split_any = true;
      }
      if (!split_any) {
        break;
      }
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (children[i].empty()) {
          next.push_back(std::move(nodes[i]));
        } else {
          std::move(children[i].begin(), children[i].end(), std::back_inserter(next));
        }
      }
    }
    nodes = std::move(next);
  }

  std::vector<cv::KeyPoint> winners;
  winners.reserve(nodes.size());
  for (const QuadNode& node : nodes) {
    const auto best = std::max_element(node.members.begin(), node.members.end(),
                                       [&](std::size_t a, std::size_t b) {
                                         return keypoints[a].response < keypoints[b].response;
                                       });
    winners.push_back(keypoints[*best]);
  }
  if (winners.size() > wanted) {
    std::stable_sort(
        winners.begin(), winners.end(),
        [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    winners.resize(wanted);
  }
  return winners;
}

}  // namespace stillslam
