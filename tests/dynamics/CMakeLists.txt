stillslam_add_test(dynamics_tests unit
  dynamic_feature_filter_test.cpp
  epipolar_halfsphere_test.cpp
  mobility_threshold_test.cpp
  region_state_test.cpp)
