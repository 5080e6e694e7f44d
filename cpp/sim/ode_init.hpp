// SPDX-License-Identifier: MIT
#pragma once

namespace xcsrr::sim {

// Initialises ODE once per process (dInitODE2) and allocates ODE's per-thread data for
// the calling thread; call before any ODE function on every thread that uses ODE.
void ensure_ode();

}  // namespace xcsrr::sim
