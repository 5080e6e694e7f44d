// SPDX-License-Identifier: MIT
#pragma once
#include <nanobind/nanobind.h>

namespace xcsrr::bindings {

void bind_params(nanobind::module_& m);
void bind_cluster(nanobind::module_& m);
void bind_agent(nanobind::module_& m);
#ifdef XCSRR_WITH_SIM
void bind_plants(nanobind::module_& m);  // sim/plants.cpp
void bind_loop(nanobind::module_& m);    // loop/loop.cpp
#endif

// The renderer binds into its own module, xcsrr._render (render/module.cpp).
void bind_render(nanobind::module_& m);  // render/render.cpp

}  // namespace xcsrr::bindings
