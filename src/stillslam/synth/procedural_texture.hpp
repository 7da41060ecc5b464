#pragma once
// Procedural surface textures that give FAST/ORB corners at every viewing distance: fractal value
// noise (octaves from 40 cm down to 6 mm lattice spacing) mixing a per-surface palette, a
// thresholded noise layer with crisp edges, and random blobs, bars, lines and checker patches.
// Everything is drawn in surface coordinates (metres), so the texture is view-consistent, and
// derived only from `key`, so it is deterministic and never repeats across surfaces.
#include <cstdint>

#include <opencv2/core.hpp>

namespace stillslam::synth {

struct ProceduralTextureSpec {
  double width = 1.0;         // m along the surface's u axis
  double height = 1.0;        // m along the surface's v axis
  double texel_size = 0.003;  // m per texel
  std::uint64_t key = 0;      // random stream of this surface
};

// CV_8UC3 (BGR), ceil(width / texel_size) + 1 columns by ceil(height / texel_size) + 1 rows,
// texel (i, j) centred at surface point (i, j) * texel_size.
cv::Mat generate_procedural_texture(const ProceduralTextureSpec& spec);

// A weakly textured surface with strong straight edges (the weak_texture scenario): one flat
// colour with faint, smooth shading (a few grey levels, below any FAST threshold), crossed by
// a few bold dark bands that run the whole length or height of the surface, like skirting,
// rails and panel joints, and, on surfaces of 3 m^2 or more, one small richly textured patch
// (a poster) per 3 m^2. Elsewhere corners exist only where bands cross or meet the surface's
// border. Same size and layout as generate_procedural_texture.
cv::Mat generate_plain_texture(const ProceduralTextureSpec& spec);

}  // namespace stillslam::synth
