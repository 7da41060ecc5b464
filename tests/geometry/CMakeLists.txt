# tests of geometry/ are added as they land
stillslam_add_test(geometry_tests unit se3_test.cpp plucker_line_test.cpp pose_interpolation_test.cpp)
