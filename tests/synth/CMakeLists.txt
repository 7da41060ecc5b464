# Fast checks of the generator (label unit, run under the sanitizers).
stillslam_add_test(synth_tests unit
  settings_texture_test.cpp
  shapes_test.cpp
  sequence_test.cpp
  exposure_test.cpp
  dataset_writer_test.cpp
  euroc_layout_test.cpp)
# The command test runs the CLI (no target when its label is not built: STILLSLAM_TEST_LABELS).
if(TARGET synth_tests)
  add_dependencies(synth_tests stillslam_cli)
endif()
# Full-resolution texture quality (ORB coverage, anti-aliasing): slower, label integration.
stillslam_add_test(synth_quality_tests integration texture_quality_test.cpp)
