#pragma once
// Viewer.*: what `run --viewer` publishes and how much its server takes. Nothing here changes
// tracking; without --viewer none of it is used.
namespace stillslam {

struct ViewerSettings {
  // Viewer.mapEveryFrames: a map snapshot after every keyframe insertion, and otherwise after
  // this many frames (a map that only moves through bundle adjustment still gets redrawn).
  int map_every_frames = 10;
  // Viewer.maxClients: event streams served at once; one more is answered 503.
  int max_clients = 8;
  // Viewer.jpegQuality: the frame view's JPEG quality, 1..100.
  int jpeg_quality = 80;
  // Viewer.imageWidth: frames wider than this are scaled down for the page (pixels).
  int image_width = 640;
};

}  // namespace stillslam
