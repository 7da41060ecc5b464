target_sources(stillslam PRIVATE
  frame_builder.cpp
  stereo_observations.cpp
  pose_refinement.cpp
  local_map_tracker.cpp
  keyframe_policy.cpp
  keyframe_inserter.cpp
  relocalizer.cpp
  frame_bow.cpp
  map_initializer.cpp
  two_view_initializer.cpp
  tracker.cpp)
