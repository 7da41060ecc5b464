target_sources(stillslam PRIVATE atomic_file.cpp byte_io.cpp json_file.cpp opencv_yaml.cpp process_memory.cpp
                                 run_length_mask.cpp source_tree.cpp termination_signals.cpp)
# The one file that knows the checkout's path (see source_tree.hpp).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/source_tree.cpp TARGET_DIRECTORY stillslam
  PROPERTIES COMPILE_DEFINITIONS "STILLSLAM_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
