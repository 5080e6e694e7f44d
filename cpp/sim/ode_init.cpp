// SPDX-License-Identifier: MIT
#include "sim/ode_init.hpp"

#include <mutex>
#include <stdexcept>

namespace xcsrr::sim {

void ensure_ode() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    if (!dAllocateODEDataForThread(dAllocateMaskAll))
      throw std::runtime_error("ODE could not allocate its data for this thread");
    thread_ready = true;
  }
}

dWorldID create_world(dThreadingImplementationID& threading) {
  ensure_ode();
  threading = dThreadingAllocateSelfThreadedImplementation();
  if (!threading) throw std::runtime_error("ODE could not allocate a threading implementation");
  dWorldID world = dWorldCreate();
  dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading),
                                       threading);
  return world;
}

void destroy_world(dWorldID& world, dThreadingImplementationID& threading) {
  if (world) {
    ensure_ode();  // the thread that frees a world may not be the one that stepped it
    dWorldDestroy(world);
  }
  world = nullptr;
  if (threading) dThreadingFreeImplementation(threading);
  threading = nullptr;
}

}  // namespace xcsrr::sim
