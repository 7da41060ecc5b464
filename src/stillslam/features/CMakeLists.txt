target_sources(stillslam PRIVATE
  adaptive_threshold.cpp
  feature_grid.cpp
  feature_subset.cpp
  lbd_descriptor.cpp
  line_extractor.cpp
  line_matcher.cpp
  orb_descriptor.cpp
  orb_extractor.cpp
  orb_matcher.cpp
  quadtree_distribution.cpp
  scale_pyramid.cpp
  stereo_matcher.cpp)

# Hamming distances are popcounts; without the instruction GCC calls a slow library routine.
# Every x86-64 CPU since 2008 has POPCNT (x86-64-v2), so we enable it for the matcher only.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mpopcnt STILLSLAM_HAS_MPOPCNT)
if(STILLSLAM_HAS_MPOPCNT)
  set_source_files_properties(orb_matcher.cpp TARGET_DIRECTORY stillslam
                              PROPERTIES COMPILE_OPTIONS -mpopcnt)
endif()
