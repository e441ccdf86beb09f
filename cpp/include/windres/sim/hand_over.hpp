#pragma once
// The slot in which a team member hands one of its drones' next state to the others: one cache
// line, written with streaming (non-temporal) stores. An ordinary store to a line that another
// core read the step before must first take that line back from the other core (a read-for-
// ownership, 150-220 ns on this project's 2-vCPU VM: bench/bench_worker_team.cpp), and a few dozen
// of them fill the store buffer and stall the writer; a streaming store writes the whole line
// without reading it (docs/simulator.md, section 6). The writer must call `publish_hand_overs()` before it
// signals that its slots are ready: streaming stores are not ordered by a release store.
#include <Eigen/Core>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace windres::sim {

struct alignas(64) HandOver {
  double p[3], v[3];
  double speed;  // |v|, computed once by the writer
  double unused;

  void write(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, double norm) {
#if defined(__SSE2__)
    _mm_stream_pd(p, _mm_set_pd(position.y(), position.x()));
    _mm_stream_pd(p + 2, _mm_set_pd(velocity.x(), position.z()));  // p[2], v[0]: adjacent
    _mm_stream_pd(v + 1, _mm_set_pd(velocity.z(), velocity.y()));
    _mm_stream_pd(&speed, _mm_set_pd(0.0, norm));  // the full line: no partial write-back
#else
    for (int a = 0; a < 3; ++a) {
      p[a] = position[a];
      v[a] = velocity[a];
    }
    speed = norm;
#endif
  }
  Eigen::Vector3d position() const { return Eigen::Vector3d(p[0], p[1], p[2]); }
  Eigen::Vector3d velocity() const { return Eigen::Vector3d(v[0], v[1], v[2]); }
};
static_assert(sizeof(HandOver) == 64, "one hand-over slot per cache line");

// Orders the streaming stores before the stores that follow (the arrival signal).
inline void publish_hand_overs() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace windres::sim
