// SPDX-License-Identifier: MIT
#include "../bindings.hpp"

namespace xcsrr::bindings {

void bind_render(nanobind::module_& m);  // render.cpp

void bind_sim(nanobind::module_& m) { bind_render(m); }

}  // namespace xcsrr::bindings
