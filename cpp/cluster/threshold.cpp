// SPDX-License-Identifier: MIT
// adaptive_threshold (declared in cluster/cluster.hpp).
#include <algorithm>
#include <cmath>

#include "cluster/cluster.hpp"

namespace xcsrr {

double adaptive_threshold(const double* points, const double* weights, int n, int dim, double base,
                          double k) {
  if (n < 2 || dim < 1) return base;
  double wsum = 0.0;
  for (int i = 0; i < n; ++i) wsum += weights ? weights[i] : 1.0;
  if (!(wsum > 0.0)) return base;
  // Weighted variance per coordinate (two passes, nothing allocated).
  double var = 0.0;
  for (int j = 0; j < dim; ++j) {
    double mean = 0.0;
    for (int i = 0; i < n; ++i) mean += (weights ? weights[i] : 1.0) * points[i * dim + j];
    mean /= wsum;
    double v = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e = points[i * dim + j] - mean;
      v += (weights ? weights[i] : 1.0) * e * e;
    }
    var += v / wsum;
  }
  const double sigma = std::sqrt(var / dim);
  const double t = k * sigma * std::pow(wsum, -1.0 / (dim + 4));
  return std::min(4.0 * base, std::max(0.25 * base, t));
}

}  // namespace xcsrr
