// SPDX-License-Identifier: MIT
#pragma once
#include <nanobind/nanobind.h>

namespace xcsrr::bindings {

void bind_params(nanobind::module_& m);
void bind_cluster(nanobind::module_& m);
void bind_agent(nanobind::module_& m);
#ifdef XCSRR_WITH_SIM
void bind_sim(nanobind::module_& m);  // cpp/bindings/sim/
#endif

}  // namespace xcsrr::bindings
