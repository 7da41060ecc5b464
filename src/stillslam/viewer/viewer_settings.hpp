#pragma once
// Viewer.*: what `run --viewer` publishes and how much its server takes. Nothing here changes
// tracking; without --viewer none of it is used.
namespace stillslam {

struct ViewerSettings {
  // Viewer.mapEveryFrames: a map snapshot after every keyframe insertion, and otherwise after
  // this many frames (a map that only moves through bundle adjustment still gets redrawn).
  int map_every_frames = 10;
  // Viewer.framesPerSecond: frame snapshots (so frame events and frame images) per second, at
  // most. A page needs no more to follow the run, and each costs the page a JPEG decode and the
  // server an encode; 10 is a third of a 30 Hz camera's frames.
  int frames_per_second = 10;
  // Viewer.mapsPerSecond: map snapshots per second, at most. Each copies the whole map on the
  // tracking thread and makes every page parse and upload it; a map grows by a keyframe or two a
  // second, so 2 shows it grow without redoing that work at every keyframe.
  int maps_per_second = 2;
  // Viewer.maxClients: event streams served at once; one more is answered 503.
  int max_clients = 8;
  // Viewer.jpegQuality: the frame view's JPEG quality, 1..100.
  int jpeg_quality = 80;
  // Viewer.imageWidth: frames wider than this are scaled down for the page (pixels).
  int image_width = 640;
};

}  // namespace stillslam
