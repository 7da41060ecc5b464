stillslam_add_test(report_tests unit run_report_test.cpp)
