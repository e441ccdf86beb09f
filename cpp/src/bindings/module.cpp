// The windres._core Python extension: the C++ core, one binding function per area.
#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "windres C++ core: buffers, reservation grid, pairwise delays, schedule search, simulator";
  windres::bindings::bind_geometry(m);
  windres::bindings::bind_motion(m);
  windres::bindings::bind_grid(m);
  windres::bindings::bind_schedule(m);
  windres::bindings::bind_sim(m);
  windres::bindings::bind_smooth_pairs(m);
}
