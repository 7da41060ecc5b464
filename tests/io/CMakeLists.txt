stillslam_add_test(trajectory_io_tests unit trajectory_io_test.cpp)
stillslam_add_test(io_tests unit tum_file_list_test.cpp rgbd_dataset_test.cpp
                   frame_prefetcher_test.cpp euroc_dataset_test.cpp ground_truth_masks_test.cpp
                   download_datasets_script_test.cpp
                   THREADS "*FramePrefetcher*")
