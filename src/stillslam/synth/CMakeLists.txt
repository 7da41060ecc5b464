# Synthetic RGB-D sequences: procedural room, camera path, ray-casting renderer, TUM writer.
target_sources(stillslam PRIVATE
  synth_settings.cpp
  texture.cpp
  procedural_texture.cpp
  shapes.cpp
  scene.cpp
  camera_path.cpp
  renderer.cpp
  synthetic_sequence.cpp
  dataset_writer.cpp
  euroc_layout.cpp)
