stillslam_add_test(solve_tests unit ransac_sampling_test.cpp triangulation_test.cpp
                   fundamental_ransac_test.cpp pnp_ransac_test.cpp rigid_ransac_test.cpp
                   fundamental_real_data_test.cpp line_triangulation_test.cpp
                   homography_ransac_test.cpp two_view_reconstruction_test.cpp)
