stillslam_add_test(dense_tests unit dense_map_test.cpp dense_frame_test.cpp
                   free_space_check_test.cpp fusion_masks_test.cpp mask_spread_test.cpp)
