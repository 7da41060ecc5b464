stillslam_add_test(system_tests unit system_test.cpp run_dataset_test.cpp frame_source_test.cpp
                   THREADS "SystemApi.RealTimeMode*:*PlaybackFrameSource.*")
