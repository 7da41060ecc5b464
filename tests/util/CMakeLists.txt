# tests of util/ are added as they land
stillslam_add_test(util_tests unit atomic_file_test.cpp opencv_yaml_test.cpp run_length_mask_test.cpp
                   termination_signals_test.cpp THREADS "TerminationSignals.*")
