stillslam_add_test(features_tests unit
  adaptive_low_contrast_test.cpp
  adaptive_threshold_test.cpp
  feature_grid_test.cpp
  feature_subset_test.cpp
  lbd_descriptor_test.cpp
  line_extractor_test.cpp
  line_matcher_test.cpp
  line_matching_real_frames_test.cpp
  orb_extractor_test.cpp
  orb_matcher_test.cpp
  quadtree_distribution_test.cpp
  scale_pyramid_test.cpp
  stereo_matcher_test.cpp)

