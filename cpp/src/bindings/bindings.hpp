#pragma once
// One bind_<area>() per area of the core, called from module.cpp.
#include <pybind11/pybind11.h>

namespace windres::bindings {
void bind_geometry(pybind11::module_& m);
void bind_motion(pybind11::module_& m);
void bind_grid(pybind11::module_& m);
void bind_schedule(pybind11::module_& m);
void bind_sim(pybind11::module_& m);
void bind_smooth_pairs(pybind11::module_& m);
}  // namespace windres::bindings
