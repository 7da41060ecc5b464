stillslam_add_test(map_tests unit atlas_test.cpp map_test.cpp map_line_test.cpp)
