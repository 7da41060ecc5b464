target_sources(stillslam PRIVATE
  binary_descriptor.cpp
  bow_vector.cpp
  bow_database.cpp
  vocabulary.cpp
  vocabulary_file.cpp
  vocabulary_training.cpp
  vocabulary_images.cpp)
# Vocabulary lookup and training are Hamming distances, i.e. popcounts: without POPCNT GCC calls
# a slow library routine. Every x86-64 CPU since 2008 has it (as features/ does for its matcher).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mpopcnt STILLSLAM_LOOP_HAS_MPOPCNT)
if(STILLSLAM_LOOP_HAS_MPOPCNT)
  set_source_files_properties(vocabulary.cpp vocabulary_training.cpp TARGET_DIRECTORY stillslam
                              PROPERTIES COMPILE_OPTIONS -mpopcnt)
endif()
# Place recognition over keyframes and loop closing (the vocabulary's users).
target_sources(stillslam PRIVATE keyframe_database.cpp loop_detector.cpp loop_verifier.cpp loop_transform_estimator.cpp
                                 loop_corrector.cpp loop_closer.cpp map_merger.cpp
                                 background_global_adjustment.cpp)
