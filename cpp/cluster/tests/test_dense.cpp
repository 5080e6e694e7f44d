// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "cluster/dense.hpp"
#include "helpers.hpp"

using namespace xcsrr::cluster_detail;
using xcsrr::Linkage;
using xcsrr::cluster_test::Merge;

namespace {

const std::vector<double> kSix = {0.0, 0.0, 1.0, 0.0, 0.0, 2.0, 4.0, 1.0, 4.5, 1.5, 2.0, 3.0};

std::vector<double> lw_heights(Linkage method) {
  DenseWork ws;
  std::vector<double> h;
  auto rec = [&](int, int, double d, const double*) { h.push_back(d); };
  dense_lance_williams(kSix.data(), 6, 2, nullptr, kInf, method, ws, rec);
  return h;
}

}  // namespace

TEST_CASE("dense_centers: a 4-point median linkage worked out by hand") {
  // A(0,0) B(2,0) C(0,3) D(10,0): A+B at 2 -> (1,0); C joins at sqrt(10) -> (0.5,1.5);
  // D joins at sqrt(9.5^2 + 1.5^2) = sqrt(92.5).
  const std::vector<double> p = {0, 0, 2, 0, 0, 3, 10, 0};
  DenseWork ws;
  std::vector<Merge> m;
  std::vector<double> centers;
  auto rec = [&](int a, int b, double d, const double* c) {
    m.push_back({a, b, d});
    centers.insert(centers.end(), c, c + 2);
  };
  dense_centers(p.data(), 4, 2, nullptr, kInf, true, ws, rec);
  REQUIRE(m.size() == 3);
  CHECK(m[0] == Merge{0, 1, 2.0});
  CHECK(m[1] == Merge{0, 2, std::sqrt(10.0)});
  CHECK(m[2] == Merge{0, 3, std::sqrt(92.5)});
  CHECK(centers == std::vector<double>{1, 0, 0.5, 1.5, 5.25, 0.75});
  // A cut at 3: only the first merge.
  m.clear();
  dense_centers(p.data(), 4, 2, nullptr, 3.0, true, ws, rec);
  CHECK(m.size() == 1);
}

TEST_CASE("dense_centers: SciPy's centroid heights") {
  DenseWork ws;
  std::vector<double> h;
  auto rec = [&](int, int, double d, const double*) { h.push_back(d); };
  dense_centers(kSix.data(), 6, 2, nullptr, kInf, false, ws, rec);
  // scipy.cluster.hierarchy.linkage(X, "centroid")[:, 2] (SciPy 1.17.1)
  const double want[5] = {0.7071067811865476, 1.0, 2.0615528128088303, 2.850438562747845,
                          3.3747427885527643};
  REQUIRE(h.size() == 5);
  for (int k = 0; k < 5; ++k) CHECK(h[k] == doctest::Approx(want[k]).epsilon(1e-12));
}

TEST_CASE("dense_lance_williams: SciPy's single, complete and average heights") {
  // scipy.cluster.hierarchy.linkage(X, method)[:, 2] (SciPy 1.17.1), merge order = rows.
  const double single[5] = {0.7071067811865476, 1.0, 2.0, 2.23606797749979, 2.8284271247461903};
  const double complete[5] = {0.7071067811865476, 1.0, 2.23606797749979, 2.9154759474226504,
                              4.743416490252569};
  const double average[5] = {0.7071067811865476, 1.0, 2.118033988749895, 2.8719515360844206,
                             3.721264604087677};
  const auto hs = lw_heights(Linkage::Single), hc = lw_heights(Linkage::Complete),
             ha = lw_heights(Linkage::Average);
  REQUIRE(hs.size() == 5);
  REQUIRE(hc.size() == 5);
  REQUIRE(ha.size() == 5);
  for (int k = 0; k < 5; ++k) {
    CHECK(hs[k] == doctest::Approx(single[k]).epsilon(1e-12));
    CHECK(hc[k] == doctest::Approx(complete[k]).epsilon(1e-12));
    CHECK(ha[k] == doctest::Approx(average[k]).epsilon(1e-12));
  }
}

TEST_CASE("dense_lance_williams: weighted average is average over repeated points") {
  // Point 0 with weight 2 = point 0 twice.
  const std::vector<double> p = {0, 1, 3}, p2 = {0, 0, 1, 3};
  const double w[3] = {2, 1, 1};
  DenseWork ws;
  std::vector<double> h, h2;
  auto r1 = [&](int, int, double d, const double*) { h.push_back(d); };
  auto r2 = [&](int, int, double d, const double*) { h2.push_back(d); };
  dense_lance_williams(p.data(), 3, 1, w, kInf, Linkage::Average, ws, r1);
  dense_lance_williams(p2.data(), 4, 1, nullptr, kInf, Linkage::Average, ws, r2);
  REQUIRE(h.size() == 2);
  CHECK(h[1] == h2[2]);
}
