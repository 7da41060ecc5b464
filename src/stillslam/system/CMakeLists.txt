target_sources(stillslam PRIVATE frame_source.cpp run_statistics.cpp sequence_runner.cpp
                                 progress_display.cpp run_outputs.cpp mapping_runner.cpp
                                 slam_system.cpp tracker_factory.cpp system.cpp
                                 stereo_setup.cpp run_dataset.cpp)
