# libFuzzer targets, one per parser of outside input (scripts/fuzz.sh builds and runs them).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "STILLSLAM_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

# Only the sources the parsers need, instrumented for coverage and checked by ASan + UBSan.
set(src ${PROJECT_SOURCE_DIR}/src/stillslam)
add_library(stillslam_parsers STATIC
  ${src}/util/atomic_file.cpp
  ${src}/util/byte_io.cpp
  ${src}/util/opencv_yaml.cpp
  ${src}/geometry/so3.cpp
  ${src}/geometry/se3.cpp
  ${src}/camera/pinhole_camera.cpp
  ${src}/dynamics/dynamics_settings.cpp
  ${src}/semantics/class_policy.cpp
  ${src}/semantics/portrait_mask_settings.cpp
  ${src}/settings/setting_value.cpp
  ${src}/settings/settings_registry.cpp
  ${src}/settings/settings.cpp
  ${src}/settings/semantic_setting_keys.cpp
  ${src}/settings/enhance_setting_keys.cpp
  ${src}/settings/stereo_setting_keys.cpp
  ${src}/settings/line_setting_keys.cpp
  ${src}/settings/monocular_setting_keys.cpp
  ${src}/settings/dense_setting_keys.cpp
  ${src}/settings/viewer_setting_keys.cpp
  ${src}/settings/report_setting_keys.cpp
  ${src}/settings/portrait_setting_keys.cpp
  ${src}/semantics/coco_classes.cpp
  ${src}/io/tum_file_list.cpp
  ${src}/io/trajectory_io.cpp
  ${src}/io/image_validation.cpp
  ${src}/io/rgbd_dataset.cpp
  ${src}/io/euroc_dataset.cpp
  ${src}/io/ground_truth_masks.cpp
  ${src}/loop/binary_descriptor.cpp
  ${src}/loop/bow_vector.cpp
  ${src}/loop/vocabulary.cpp
  ${src}/loop/vocabulary_file.cpp
  ${src}/semantics/sha256.cpp
  ${src}/features/scale_pyramid.cpp
  ${src}/features/feature_grid.cpp
  ${src}/features/orb_matcher.cpp
  ${src}/geometry/plucker_line.cpp
  ${src}/map/frame.cpp
  ${src}/map/keyframe.cpp
  ${src}/map/landmark.cpp
  ${src}/map/map_point.cpp
  ${src}/map/map_line.cpp
  ${src}/map/map.cpp
  ${src}/map/distinctive_descriptor.cpp
  ${src}/persistence/map_file_format.cpp
  ${src}/persistence/map_encoding.cpp
  ${src}/persistence/map_decoding.cpp
  ${src}/persistence/map_file.cpp
  ${src}/util/json_file.cpp
  ${src}/benchmark/bench_jobs.cpp
  ${src}/benchmark/bench_results.cpp)
target_include_directories(stillslam_parsers PUBLIC ${PROJECT_SOURCE_DIR}/src
                                                    ${PROJECT_SOURCE_DIR}/include)
target_include_directories(stillslam_parsers SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stillslam_parsers
  PUBLIC Eigen3::Eigen ${OpenCV_LIBS} spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE stillslam_warnings)
# -fno-sanitize-recover: a UBSan finding aborts, so libFuzzer records it as a crash.
set(stillslam_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer -g)
target_compile_options(stillslam_parsers PUBLIC ${stillslam_fuzz_flags})
target_link_options(stillslam_parsers PUBLIC -fsanitize=address,undefined)

foreach(target settings overrides tum_list rgbd_dataset trajectory euroc_camera euroc_csv vocabulary
               ground_truth_masks bench_files map_file)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE stillslam_parsers stillslam_warnings)
  target_compile_definitions(${target}_fuzzer PRIVATE
                             STILLSLAM_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
