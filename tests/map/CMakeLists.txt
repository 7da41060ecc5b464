stillslam_add_test(map_tests unit map_test.cpp map_line_test.cpp)
