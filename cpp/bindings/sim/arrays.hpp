// SPDX-License-Identifier: MIT
#pragma once
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <utility>
#include <vector>

namespace xcsrr::bindings {

using Array = nanobind::ndarray<nanobind::numpy, double>;
using InArray = nanobind::ndarray<const double, nanobind::c_contig, nanobind::device::cpu>;

// Moves a vector into a NumPy array of shape (rows,) when cols < 0, else (rows, cols).
inline Array to_numpy(std::vector<double>&& v, std::size_t rows, long cols = -1) {
  auto* p = new std::vector<double>(std::move(v));
  nanobind::capsule owner(p, [](void* x) noexcept { delete static_cast<std::vector<double>*>(x); });
  if (cols < 0) return Array(p->data(), {rows}, owner);
  return Array(p->data(), {rows, static_cast<std::size_t>(cols)}, owner);
}

inline Array copy_numpy(const double* v, std::size_t n) {
  return to_numpy(std::vector<double>(v, v + n), n);
}

}  // namespace xcsrr::bindings
