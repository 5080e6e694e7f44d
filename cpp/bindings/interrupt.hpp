// SPDX-License-Identifier: MIT
// Long C++ work that Ctrl-C stops: the work runs in pieces with the GIL released and,
// about every kSignalCheckSeconds, takes the GIL back to run Python's signal handlers; a
// handler that raises (KeyboardInterrupt) ends the work with its exception. The core
// knows nothing of it: it is called piece by piece, each piece as it runs alone, so the
// results are those of one call.
#pragma once
#include <Python.h>
#include <nanobind/nanobind.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <functional>

namespace xcsrr::bindings {

constexpr double kSignalCheckSeconds = 0.1;

// work(begin, end) over [0, n) in pieces of at most `piece` items; called with the GIL
// released (it is taken only to check for signals between pieces).
template <class F>
void in_pieces(std::size_t n, std::size_t piece, F&& work) {
  using clock = std::chrono::steady_clock;
  auto last = clock::now();
  for (std::size_t b = 0; b < n; b += piece) {
    const std::size_t e = std::min(n, b + piece);
    work(b, e);
    if (e < n &&
        std::chrono::duration<double>(clock::now() - last).count() >= kSignalCheckSeconds) {
      nanobind::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw nanobind::python_error();
      last = clock::now();
    }
  }
}

// A stop check for a loop that polls one (loop::LoopOptions::stop), called with the GIL
// released: about every kSignalCheckSeconds it takes the GIL to run Python's signal
// handlers and is true once one raised (its exception stays set for python_error).
inline std::function<bool()> signal_check() {
  using clock = std::chrono::steady_clock;
  return [last = clock::now()]() mutable {
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last).count() < kSignalCheckSeconds) return false;
    last = now;
    nanobind::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  };
}

}  // namespace xcsrr::bindings
