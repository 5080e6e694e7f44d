// SPDX-License-Identifier: MIT
// Test helpers: random point sets and partition comparison.
#pragma once
#include <cmath>
#include <map>
#include <random>
#include <vector>

namespace xcsrr::cluster_test {

// n points of dim coordinates in [0, 1); grid > 0 rounds them to multiples of 1 / grid
// (exact ties and duplicates).
inline std::vector<double> random_points(unsigned seed, int n, int dim, int grid = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> p(static_cast<std::size_t>(n) * dim);
  for (double& v : p) {
    v = u(rng);
    if (grid > 0) v = std::floor(v * grid) / grid;
  }
  return p;
}

// n points in k clumps of spread s around random centers in [0, 1]^dim; lattice > 0
// rounds them to multiples of 1 / lattice (exact ties, pairs exactly one lattice step
// apart, and duplicates).
inline std::vector<double> clumped(unsigned seed, int n, int dim, int k, double s,
                                   int lattice = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, s);
  std::vector<double> c(static_cast<std::size_t>(k) * dim), p(static_cast<std::size_t>(n) * dim);
  for (double& v : c) v = u(rng);
  for (int i = 0; i < n; ++i) {
    const int j = static_cast<int>(rng() % k);
    for (int d = 0; d < dim; ++d) {
      double v = c[j * dim + d] + g(rng);
      if (lattice > 0) v = std::round(v * lattice) / lattice;
      p[i * dim + d] = v;
    }
  }
  return p;
}

inline std::vector<double> random_weights(unsigned seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> u(1, 5);
  std::vector<double> w(n);
  for (double& v : w) v = u(rng);
  return w;
}

// Labels by first appearance of the group of each element.
inline std::vector<int> canonical(const std::vector<int>& groups) {
  std::map<int, int> seen;
  std::vector<int> out;
  for (int g : groups) out.push_back(seen.emplace(g, static_cast<int>(seen.size())).first->second);
  return out;
}

struct Merge {
  int a, b;
  double d;
  bool operator==(const Merge& o) const { return a == o.a && b == o.b && d == o.d; }
};

}  // namespace xcsrr::cluster_test
