// SPDX-License-Identifier: MIT
#include "sim/ode_init.hpp"

#include <ode/ode.h>

#include <mutex>

namespace xcsrr::sim {

void ensure_ode() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

}  // namespace xcsrr::sim
