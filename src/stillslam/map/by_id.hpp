#pragma once
// Orders map objects by id, not by address, so iteration order (and with it every result)
// does not depend on where the allocator put things.

namespace stillslam {

template <typename T>
struct ById {
  bool operator()(const T* a, const T* b) const { return a->id() < b->id(); }
};

}  // namespace stillslam
