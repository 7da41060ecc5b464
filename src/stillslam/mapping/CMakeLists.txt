target_sources(stillslam PRIVATE
  keyframe_integration.cpp
  landmark_culling.cpp
  landmark_triangulation.cpp
  neighbour_fusion.cpp
  local_bundle_adjustment.cpp
  global_bundle_adjustment.cpp
  keyframe_culling.cpp
  local_mapper.cpp)
