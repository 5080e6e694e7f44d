// SPDX-License-Identifier: MIT
#include "cluster/cluster.hpp"

#include <nanobind/eigen/dense.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include "bindings.hpp"
#include "ndarray.hpp"

namespace nb = nanobind;

namespace xcsrr::bindings {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Points = In<double, nb::ndim<2>>;
using Weights = In<double, nb::ndim<1>>;

// Shapes are checked here; values (NaN, weights > 0) in python/xcsrr/cluster.py.
static const double* weights_of(const std::optional<Weights>& w, size_t n) {
  if (!w) return nullptr;
  need(w->shape(0) == n, "weights must have one entry per point");
  return w->data();
}

void bind_cluster(nb::module_& m) {
  m.def(
      "linkage",
      [](Points points, const std::string& method, std::optional<Weights> weights) {
        const Linkage l = linkage_from_string(method);
        const int n = static_cast<int>(points.shape(0));
        const int dim = static_cast<int>(points.shape(1));
        const double* w = weights_of(weights, points.shape(0));
        RowMatrix Z(n > 0 ? n - 1 : 0, 4);
        {
          nb::gil_scoped_release release;
          Clusterer c;
          c.linkage(points.data(), n, dim, w, l, Z.data());
        }
        return Z;
      },
      nb::arg("points"), nb::arg("method"), nb::arg("weights").none());
  m.def(
      "cluster_actions",
      [](Points points, double threshold, const std::string& method,
         std::optional<Weights> weights) {
        const Linkage l = linkage_from_string(method);
        const int n = static_cast<int>(points.shape(0));
        const int dim = static_cast<int>(points.shape(1));
        const double* w = weights_of(weights, points.shape(0));
        int* labels = new int[n > 0 ? n : 1];
        nb::capsule owner(labels, [](void* p) noexcept { delete[] static_cast<int*>(p); });
        {
          nb::gil_scoped_release release;
          Clusterer c;
          c.cut(points.data(), n, dim, w, threshold, l, labels);
        }
        return nb::ndarray<nb::numpy, int, nb::ndim<1>>(labels, {static_cast<size_t>(n)}, owner);
      },
      nb::arg("points"), nb::arg("threshold"), nb::arg("method"), nb::arg("weights").none());
  m.def(
      "adaptive_threshold",
      [](Points points, double base, double k, std::optional<Weights> weights) {
        const double* w = weights_of(weights, points.shape(0));
        return adaptive_threshold(points.data(), w, static_cast<int>(points.shape(0)),
                                  static_cast<int>(points.shape(1)), base, k);
      },
      nb::arg("points"), nb::arg("base"), nb::arg("k"), nb::arg("weights").none());
}

}  // namespace xcsrr::bindings
