// SPDX-License-Identifier: MIT
// The one place that says how arrays cross the binding: input views and NumPy outputs
// that own their memory.
#pragma once
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <initializer_list>
#include <utility>
#include <vector>

namespace xcsrr::bindings {

// A read-only C-contiguous CPU array (arguments; NumPy converts other layouts).
template <class T, class... Extra>
using In = nanobind::ndarray<const T, nanobind::c_contig, nanobind::device::cpu, Extra...>;
// A writable C-contiguous CPU array the caller provides (output buffers).
template <class T, class... Extra>
using InOut = nanobind::ndarray<T, nanobind::c_contig, nanobind::device::cpu, Extra...>;
// A NumPy array returned to Python; it owns its memory.
template <class T, class... Extra>
using Out = nanobind::ndarray<nanobind::numpy, T, Extra...>;

// A NumPy array of the given shape on a new zero-filled buffer it owns.
template <class T, class... Extra>
Out<T, Extra...> owned(std::initializer_list<std::size_t> shape) {
  std::size_t n = 1;
  for (std::size_t s : shape) n *= s;
  T* data = new T[n > 0 ? n : 1]();
  nanobind::capsule owner(data, [](void* p) noexcept { delete[] static_cast<T*>(p); });
  return Out<T, Extra...>(data, shape.size(), shape.begin(), owner);
}

// A NumPy array of the given shape that takes over v (v.size() is the product of shape);
// an empty v still gets a buffer (NumPy wants a valid pointer).
template <class T>
Out<T> to_numpy(std::vector<T>&& v, std::initializer_list<std::size_t> shape) {
  if (v.capacity() == 0) v.reserve(1);
  auto* p = new std::vector<T>(std::move(v));
  nanobind::capsule owner(p, [](void* x) noexcept { delete static_cast<std::vector<T>*>(x); });
  return Out<T>(p->data(), shape.size(), shape.begin(), owner);
}

// A NumPy vector holding a copy of n values.
template <class T>
Out<T> copy_numpy(const T* v, std::size_t n) {
  return to_numpy(std::vector<T>(v, v + n), {n});
}

// Argument checks: a ValueError with msg unless ok.
inline void need(bool ok, const char* msg) {
  if (!ok) throw nanobind::value_error(msg);
}

}  // namespace xcsrr::bindings
