target_sources(stillslam PRIVATE
  camera_motion_history.cpp
  carried_detections.cpp
  dynamic_feature_filter.cpp
  dynamic_rejection.cpp
  dynamics_settings.cpp
  epipolar_check.cpp
  ground_truth_detections.cpp
  mobility_threshold.cpp
  region_state.cpp
  semantic_regions.cpp)
