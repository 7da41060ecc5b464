# Google Benchmark executables. Add one with
#   stillslam_add_benchmark(<name> <sources>...)
# It links the library, gets the project's warnings, and knows where ../shared is
# (stillslam::test::shared_dir() of tests/support/build_paths.hpp: $STILLSLAM_SHARED_DIR, else
# ../shared beside the checkout).
# Run with --benchmark_repetitions=10 --benchmark_report_aggregates_only=true for medians.
function(stillslam_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE stillslam stillslam_test_support stillslam_warnings
                                        benchmark::benchmark)
endfunction()

stillslam_add_benchmark(feature_bench feature_bench.cpp)
stillslam_add_benchmark(optimize_bench optimize_bench.cpp)
stillslam_add_benchmark(detector_bench detector_bench.cpp)
stillslam_add_benchmark(line_bench line_bench.cpp)
stillslam_add_benchmark(dynamics_bench dynamics_bench.cpp)
stillslam_add_benchmark(enhance_bench enhance_bench.cpp)

# The blur measure over real sequences (a plain program printing one table): what
# Enhance.blurThreshold is set from.
add_executable(blur_survey blur_survey.cpp)
target_link_libraries(blur_survey PRIVATE stillslam stillslam_warnings CLI11::CLI11)
add_executable(deblur_oracle deblur_oracle.cpp)
target_link_libraries(deblur_oracle PRIVATE stillslam stillslam_warnings CLI11::CLI11)

# How carried (warped) masks compare with the frame's own by age: the measurement behind
# Dynamics.carriedMaskMaxAgeMs (a plain program printing one table).
add_executable(carried_mask_study carried_mask_study.cpp)
target_link_libraries(carried_mask_study PRIVATE stillslam stillslam_warnings CLI11::CLI11)

# The soak benchmark: one sequence replayed for tens of thousands of frames through the
# real-time system, RSS, map size and time per frame sampled (a plain program, JSON out).
add_executable(soak_bench soak_bench.cpp)
target_link_libraries(soak_bench PRIVATE stillslam stillslam_warnings CLI11::CLI11)

# The dense map (issue 13, item 4): the people's share of a run's map against ground-truth masks,
# and the picture of a map (plain programs).
add_executable(dense_people_bench dense_people_bench.cpp)
target_link_libraries(dense_people_bench PRIVATE stillslam stillslam_warnings CLI11::CLI11)
add_executable(dense_picture dense_picture.cpp)
target_link_libraries(dense_picture PRIVATE stillslam stillslam_warnings CLI11::CLI11)
