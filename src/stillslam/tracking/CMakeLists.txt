target_sources(stillslam PRIVATE
  frame_builder.cpp
  stereo_observations.cpp
  pose_refinement.cpp
  local_map_tracker.cpp
  keyframe_policy.cpp
  keyframe_inserter.cpp
  relocalizer.cpp
  tracker.cpp)
