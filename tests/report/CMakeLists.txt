stillslam_add_test(report_tests unit run_report_test.cpp frame_thumbnails_test.cpp
                                     report_files_test.cpp)
