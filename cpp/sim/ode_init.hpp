// SPDX-License-Identifier: MIT
#pragma once
#include <ode/ode.h>

namespace xcsrr::sim {

// Initialises ODE once per process (dInitODE2) and allocates ODE's per-thread data for
// the calling thread; call before any ODE function on every thread that uses ODE.
void ensure_ode();

// A world that steps on a threading implementation of its own (self-threaded: the
// stepping thread does all the work, as with ODE's default). ODE's default is one
// implementation shared by every world of the process, whose job list is not safe when
// worlds step in different threads at once: a thread may release another world's jobs
// ("ReleaseAJob" assertions, corrupted step arenas). Results are those of the default.
// destroy_world frees the world, then its implementation (the world uses it to free
// its own threading resources), and nulls both; it accepts null handles.
dWorldID create_world(dThreadingImplementationID& threading);
void destroy_world(dWorldID& world, dThreadingImplementationID& threading);

}  // namespace xcsrr::sim
