// SPDX-License-Identifier: MIT
// The learner as Python sees it: xcsrr::Agent plus the lock that serialises one agent's
// use from several Python threads. The core stays a plain single-threaded value type;
// the lock exists because the bindings release the GIL (predict, loop.run_agent), so it
// lives here, beside the GIL.
//
// Ordering (no deadlock between the GIL and an agent's lock):
//  - a GIL-released region releases the GIL first, then locks; it unlocks before taking
//    the GIL back (ReleasedLock);
//  - a GIL-held method try_locks, and if the agent is busy waits for the lock with the
//    GIL released (HeldLock).
// So no thread blocks on an agent's lock while holding the GIL, and a thread holding an
// agent's lock waits for the GIL only in HeldLock, right after it got the lock. Locked
// regions run only C++ (no Python object is made or dropped in them), so no Python code
// (a finalizer, say) can run with the lock held and call back into the same agent.
#pragma once
#include <nanobind/nanobind.h>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "xcsrr/agent.hpp"

namespace xcsrr::bindings {

class BoundAgent : public Agent {
 public:
  using Agent::Agent;
  // A copy of a core agent (copy(), deserialize()) with a fresh lock.
  explicit BoundAgent(const Agent& a) : Agent(a) {}
  BoundAgent(const BoundAgent&) = delete;
  BoundAgent& operator=(const BoundAgent&) = delete;

  std::mutex& mutex() const { return mu_; }
  // The thread holding the lock while the GIL is released (default id: none). A
  // GIL-released region takes the GIL back between its pieces to run signal handlers
  // (interrupt.hpp); a handler that calls the same agent from that thread is refused
  // instead of waiting for ever on its own lock.
  std::atomic<std::thread::id>& owner() const { return owner_; }

 private:
  mutable std::mutex mu_;
  mutable std::atomic<std::thread::id> owner_{};
};

// Lock an agent from a method that holds the GIL.
class HeldLock {
 public:
  explicit HeldLock(const BoundAgent& a) : mu_(a.mutex()) {
    if (!mu_.try_lock()) {
      if (a.owner().load() == std::this_thread::get_id())
        throw std::runtime_error(
            "the agent is busy in this thread (a signal handler called it "
            "during predict)");
      nanobind::gil_scoped_release release;
      mu_.lock();
    }
  }
  ~HeldLock() { mu_.unlock(); }
  HeldLock(const HeldLock&) = delete;
  HeldLock& operator=(const HeldLock&) = delete;

 private:
  std::mutex& mu_;
};

// Release the GIL, then lock the agent; on leaving unlock, then take the GIL back.
class ReleasedLock {
 public:
  explicit ReleasedLock(const BoundAgent& a) : lock_(a.mutex()), owner_(a.owner()) {}

 private:
  struct Owner {
    explicit Owner(std::atomic<std::thread::id>& o) : o(o) { o = std::this_thread::get_id(); }
    ~Owner() { o = std::thread::id(); }
    std::atomic<std::thread::id>& o;
  };
  nanobind::gil_scoped_release release_;  // declared first: made first, undone last
  std::lock_guard<std::mutex> lock_;
  Owner owner_;  // set once locked, cleared before unlocking
};

// f() with the agent locked from a GIL-held method.
template <class F>
auto locked(const BoundAgent& a, F&& f) {
  HeldLock lock(a);
  return f();
}

}  // namespace xcsrr::bindings
