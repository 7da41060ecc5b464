#pragma once
// Settings of the dense map built after a run (`run --dense-map`, Dense.* keys). Defaults are
// for TUM-like RGB-D (Kinect v1 / Xtion at 640 x 480 in rooms a few metres across).
namespace stillslam {

struct DenseSettings {
  // Dense.enabled (`run --dense-map`): fuse the keyframes into a TSDF and an OctoMap after the
  // final bundle adjustment and write dense_map.ply and dense_map.bt.
  bool enabled = false;
  // Dense.voxelSize (m): TSDF voxel edge. 2 cm is about the depth noise of a Kinect v1 at 2-3 m
  // (sigma ~ 1.5-3 cm, Nguyen et al. 2012), so finer voxels would mostly resolve noise.
  double voxel_size = 0.02;
  // Dense.truncation (m): TSDF truncation distance, 3 voxels: wider than the depth noise at the
  // far end (so one surface is not cut into two), narrow enough not to merge a chair into the
  // wall behind it.
  double truncation = 0.06;
  // Dense.maxDepth (m): depth beyond this is left out (the sensor's error grows with z^2; the
  // TUM benchmark's own tools trust depth to about 4 m).
  double max_depth = 4.0;
  // Dense.maxWeight: a voxel's running average counts at most this many observations, so a
  // surface that changes (a chair moved) is relearned within that many keyframes.
  int max_weight = 64;
  // Dense.octomapResolution (m): OctoMap leaf edge; 5 cm is the usual resolution of occupancy
  // maps for indoor navigation (octomap_server's default).
  double octomap_resolution = 0.05;
  // Dense.octomapPixelStep: every n-th pixel in each direction enters the OctoMap. At 4 m a
  // pixel is ~0.8 cm, so 2 px still samples each 5 cm leaf many times over.
  int octomap_pixel_step = 2;
  // Dense.maskDilation (px): the dynamic masks are grown by this before the depth under them is
  // removed: a person's outline in the depth image sits a few pixels off the colour image's
  // (registration, mixed pixels at depth edges).
  int mask_dilation_px = 4;
};

}  // namespace stillslam
