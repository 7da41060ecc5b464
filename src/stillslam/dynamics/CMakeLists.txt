target_sources(stillslam PRIVATE
  dynamic_feature_filter.cpp
  dynamic_rejection.cpp
  dynamics_settings.cpp
  epipolar_check.cpp
  mobility_threshold.cpp
  region_state.cpp
  semantic_regions.cpp)
