// SPDX-License-Identifier: MIT
#include <nanobind/eigen/dense.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include "bindings.hpp"
#include "xcsrr/cluster.hpp"

namespace nb = nanobind;

namespace xcsrr::bindings {

using Points = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using Weights = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

void bind_cluster(nb::module_& m) {
  m.def(
      "linkage",
      [](const Eigen::Ref<const RowMatrix>& points, const std::string& method) {
        const Linkage l = linkage_from_string(method);
        nb::gil_scoped_release release;
        return linkage(points, l);
      },
      nb::arg("points"), nb::arg("method"));
  m.def(
      "cluster_actions",
      [](Points points, double threshold, const std::string& method, std::optional<Weights> weights) {
        const Linkage l = linkage_from_string(method);
        const int n = static_cast<int>(points.shape(0));
        const int dim = static_cast<int>(points.shape(1));
        int* labels = new int[n > 0 ? n : 1];
        nb::capsule owner(labels, [](void* p) noexcept { delete[] static_cast<int*>(p); });
        {
          nb::gil_scoped_release release;
          Clusterer c;
          c.cut(points.data(), n, dim, weights ? weights->data() : nullptr, threshold, l, labels);
        }
        return nb::ndarray<nb::numpy, int, nb::ndim<1>>(labels, {static_cast<size_t>(n)}, owner);
      },
      nb::arg("points"), nb::arg("threshold"), nb::arg("method"), nb::arg("weights").none());
}

}  // namespace xcsrr::bindings
