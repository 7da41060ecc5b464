#pragma once
// A frame's bag-of-words vectors, computed once on demand (relocalisation, keyframes).
#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/map/frame.hpp"

namespace stillslam {

// Fills frame.observations().bow and feature_vector unless already filled or the frame is empty.
void compute_bow(const Vocabulary& vocabulary, Frame& frame);

}  // namespace stillslam
