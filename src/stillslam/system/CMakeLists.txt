target_sources(stillslam PRIVATE frame_source.cpp run_statistics.cpp sequence_runner.cpp
                                 progress_display.cpp run_outputs.cpp mapping_runner.cpp
                                 slam_system.cpp tracker_factory.cpp system.cpp
                                 stereo_setup.cpp run_dataset.cpp)
# The public System defaults to the vocabulary shipped in the source tree.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/system.cpp TARGET_DIRECTORY stillslam
  PROPERTIES COMPILE_DEFINITIONS
  STILLSLAM_DEFAULT_VOCABULARY="${PROJECT_SOURCE_DIR}/vocabulary/stillslam_orb_k10_l5.voc")
