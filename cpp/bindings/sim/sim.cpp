// SPDX-License-Identifier: MIT
#include "../bindings.hpp"

namespace xcsrr::bindings {

void bind_sim_plants(nanobind::module_& m);  // plants.cpp
void bind_sim_loop(nanobind::module_& m);    // loop.cpp
void bind_render(nanobind::module_& m);       // render.cpp

void bind_sim(nanobind::module_& m) {
  bind_sim_plants(m);
  bind_sim_loop(m);
  bind_render(m);
}

}  // namespace xcsrr::bindings
