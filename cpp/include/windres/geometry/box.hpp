#pragma once
// An axis-aligned box: a room to stay inside, or the broad phase of a buffer test.
#include <Eigen/Core>

namespace windres {

struct Box {
  Eigen::Vector3d low, high;
  // Inside, with a nanometre of slack for points computed on the boundary.
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= low.array() - 1e-9).all() && (p.array() <= high.array() + 1e-9).all();
  }
  // Two boxes meet unless one lies strictly beyond the other on some axis.
  bool meets(const Box& o) const {
    return (low.array() <= o.high.array()).all() && (o.low.array() <= high.array()).all();
  }
  void cover(const Box& o) {
    low = low.cwiseMin(o.low);
    high = high.cwiseMax(o.high);
  }
};

}  // namespace windres
