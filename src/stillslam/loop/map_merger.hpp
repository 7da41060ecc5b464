#pragma once
// Merging two maps of the atlas when place recognition links them (ORB-SLAM3's map merging,
// Campos et al. 2021, sec. VI-B, with the scale fixed: RGB-D and stereo observe it, so the
// link's transform is SE(3); a monocular Sim(3) merge is not implemented). The link is a
// verified loop whose candidate lies in another map than the new keyframe:
//  1. the whole absorbed map (keyframes, culled ones included, and landmarks) moves rigidly into
//     the kept map's frame by T_kept_absorbed = T_kw^-1 T_cw (the link's pose of the keyframe
//     against its own), its anchor is released and its spanning tree hangs from the candidate;
//  2. duplicated landmarks are fused and the essential graph spreads what the rigid move left
//     (loop/loop_corrector.hpp: the same correction a loop gets);
//  3. a welding bundle adjustment around the keyframe, whose window now spans both maps
//     (ORB-SLAM3's welding BA; the keyframes of the kept map that see the window hold still).
// The loop closer then runs its global bundle adjustment, as after a loop.
#include "stillslam/loop/loop_corrector.hpp"
#include "stillslam/map/atlas.hpp"
#include "stillslam/mapping/local_bundle_adjustment.hpp"

namespace stillslam {

struct MapMergeReport {
  MapIndex kept = 0;
  MapIndex absorbed = 0;
  SE3 kept_from_absorbed;                  // T_world(kept)_world(absorbed)
  double absorbed_origin_timestamp = 0.0;  // the absorbed map's first keyframe (its frame's origin)
  std::size_t moved_keyframes = 0;
  std::size_t moved_points = 0;
  std::size_t moved_lines = 0;
  LoopCorrectionReport correction;
  LocalBundleAdjustmentReport welding;
};

// `link.candidate` must lie in another map than `keyframe` (atlas.same_map is false). Mapping
// must be paused by the caller; takes the map's locks itself.
MapMergeReport merge_maps(Map& map, Atlas& atlas, KeyFrame& keyframe, const VerifiedLoop& link,
                          const LoopSettings& settings);

}  // namespace stillslam
