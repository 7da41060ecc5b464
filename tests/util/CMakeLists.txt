# tests of util/ are added as they land
stillslam_add_test(util_tests unit atomic_file_test.cpp termination_signals_test.cpp)
