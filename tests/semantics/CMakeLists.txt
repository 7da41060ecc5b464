stillslam_add_test(semantics_tests unit
  class_policy_test.cpp
  depth_segments_test.cpp
  decoders_test.cpp
  detection_provider_test.cpp
  detect_command_test.cpp
  detector_images_test.cpp
  download_script_test.cpp
  image_transform_test.cpp
  instance_masks_test.cpp
  mask_growth_test.cpp
  model_registry_test.cpp
  nms_test.cpp
  portrait_segmenter_test.cpp
  sha256_test.cpp
  support_plane_test.cpp
  vectorised_sigmoid_test.cpp
  THREADS "ThreadedDetection.*")
