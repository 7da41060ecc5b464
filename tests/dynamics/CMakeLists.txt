stillslam_add_test(dynamics_tests unit
  carried_detections_test.cpp
  dynamic_rejection_test.cpp
  dynamic_feature_filter_test.cpp
  epipolar_halfsphere_test.cpp
  ground_truth_detections_test.cpp
  mobility_threshold_test.cpp
  region_state_test.cpp)
