target_sources(stillslam PRIVATE trajectory_io.cpp)
target_sources(stillslam PRIVATE tum_file_list.cpp image_validation.cpp rgbd_dataset.cpp
                                 frame_prefetcher.cpp frame_sequence.cpp)
target_sources(stillslam PRIVATE euroc_dataset.cpp)
target_sources(stillslam PRIVATE ground_truth_masks.cpp)
target_sources(stillslam PRIVATE map_files.cpp)
