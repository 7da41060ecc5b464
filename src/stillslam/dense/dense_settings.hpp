#pragma once
// Settings of the dense map built after a run (`run --dense-map`, Dense.* keys). Defaults are
// for TUM-like RGB-D (Kinect v1 / Xtion at 640 x 480 in rooms a few metres across).
namespace stillslam {

// The free-space check (dense/free_space_check.hpp): a keyframe's depth reading is transient
// when other keyframes see clearly behind it, through the place it claims is occupied.
struct FreeSpaceSettings {
  // Dense.freeSpaceCheck: 1 = leave the transient readings out of the map, alongside the
  // dynamic masks (and independent of the detector); 0 = the dynamic masks alone.
  bool enabled = true;
  // Dense.freeSpaceViews: a reading is transient when at least this many other keyframes see
  // through it. One view can be wrong (its pose, a mixed pixel at an edge); two that agree are
  // two looks at an empty place.
  int min_views = 2;
  // Dense.freeSpaceWitnesses: each keyframe is compared with at most this many others, those
  // that see the largest share of its points (the covisible ones, whatever their time).
  int max_witnesses = 12;
  // Dense.freeSpaceOverlap: ... and only with those that see at least this share of them.
  double min_overlap = 0.2;
  // Dense.freeSpaceMargin (m): "clearly behind" is behind by more than this plus
  // freeSpaceSigmas depth-noise sigmas. 5 cm is twice the keyframes' pose error on the TUM-like
  // sequences (ATE ~2-3 cm), so a static surface is not pushed through itself by pose error.
  double margin = 0.05;
  // Dense.freeSpaceSigmas: the axial noise of the witness's reading at its depth
  // (camera/depth_noise.hpp); 3 sigmas leave 0.3 % of a surface's readings over the line.
  double noise_sigmas = 3.0;
  // Dense.freeSpaceWindow (px): the witness's nearest reading within this many pixels of the
  // projection is the one compared, so an occlusion edge a few pixels off (pose error, depth
  // registration) is not taken for a view through; the dynamic masks' dilation, 4 px.
  int window_px = 4;
  // Dense.freeSpacePixelStep: the check runs on every n-th pixel each way (witness depth is
  // kept at that resolution, 2 bytes a pixel); a person is hundreds of pixels wide.
  int pixel_step = 2;
};

// The dynamic masks grown across the person they cover (dense/mask_spread.hpp): a mask drawn
// from a box or a depth layer often stops short of an arm, a leg or the outline.
struct MaskSpreadSettings {
  // Dense.spreadMask: 1 = grow each keyframe's dynamic mask over the depth-continuous pixels next
  // to it before its depth is removed; 0 = the mask as tracking drew it (grown by
  // Dense.maskDilation only).
  bool enabled = true;
  // Dense.spreadRadius (px): at most this many steps from the mask. A bound, so that growth that
  // crosses into a still surface touching the person (the floor under the feet) stops within
  // about 10 cm at 2 m (f ~ 525-585 px).
  int radius_px = 30;
  // Dense.spreadStep: neighbouring pixels are one surface when their depths differ by at most
  // this share of the depth (semantics' same_surface, the depth masks' own test). Kinect-class
  // noise is about 1 % at 3 m, a body seen at 70 degrees steps ~1.5 % a pixel; a person's
  // outline against what is behind steps by tens of centimetres.
  double step_relative = 0.03;
  // Dense.spreadBand (m): growth starts only from the mask's pixels at most this far from the
  // reference depth of their mask region (its near part, dense/mask_spread.hpp), and reaches only
  // pixels that near: a mask drawn wider than the person (a box, the margin) also covers the
  // wall behind, which must not seed it. 0.4 m is about a person's depth extent with the arms.
  double band = 0.4;
};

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
  // Dense.freeSpace*: the keyframes' own evidence of what moved.
  FreeSpaceSettings free_space;
  // Dense.spread*: the dynamic masks grown over the rest of the person.
  MaskSpreadSettings mask_spread;
  // Dense.writeMasks: 1 = also write each keyframe's fusion mask (dense_masks/<timestamp>.png:
  // its tracking mask and what of its depth was left out, dense/fusion_masks.hpp), for
  // dense_people_bench's account of where the people's points that stayed came from.
  bool write_masks = false;
};

}  // namespace stillslam
