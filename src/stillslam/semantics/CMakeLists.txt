target_sources(stillslam PRIVATE
  class_policy.cpp
  coco_classes.cpp
  decoders.cpp
  detection.cpp
  detection_drawing.cpp
  detection_provider.cpp
  dnn_net.cpp
  image_transform.cpp
  instance_masks.cpp
  mask_growth.cpp
  mask_warp.cpp
  model_registry.cpp
  nms.cpp
  object_detector.cpp
  portrait_mask_settings.cpp
  portrait_segmenter.cpp
  sha256.cpp
  support_plane.cpp
  depth_segments.cpp)
# default_models_dir() looks for models relative to the repository the binary was built from.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/model_registry.cpp
  TARGET_DIRECTORY stillslam PROPERTIES
  COMPILE_DEFINITIONS "STILLSLAM_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
