// SPDX-License-Identifier: MIT
// Agglomerative clustering of points (the learner's actions): SciPy-compatible
// dendrograms and threshold cuts, and the adaptive threshold.
#pragma once
#include <memory>
#include <string>

namespace xcsrr {

// Agglomerative linkage methods; Median is the paper's "merge the two nearest points
// into one point at their mean" (SciPy's WPGMC), the default.
enum class Linkage { Median = 0, Centroid = 1, Single = 2, Complete = 3, Average = 4 };

Linkage linkage_from_string(const std::string& name);  // throws std::invalid_argument

// Threshold cuts and dendrograms with a reusable workspace: no heap allocation once
// warmed up to the largest (n, dim) seen. Euclidean distances.
// Merge rule everywhere: the nearest pair of clusters; exact ties go to the pair whose
// lowest member indices (i, j), i < j, are lexicographically smallest.
class Clusterer {
 public:
  Clusterer();
  ~Clusterer();
  // The workspace holds no state between cuts: a copy gets a fresh workspace of the
  // same reserved size (so a copied agent's step allocates nothing either).
  Clusterer(const Clusterer& o);
  Clusterer& operator=(const Clusterer& o);

  // The partition of SciPy's fcluster(linkage(points, method), threshold,
  // criterion="distance"): two points share a cluster iff they are joined at a height
  // <= threshold.
  // points: n rows of dim doubles, row-major. weights: n multiplicities or nullptr
  // (used by Centroid and Average; ignored by Median, Single, Complete).
  // labels: n outputs in [0, k), numbered by first appearance. Returns k.
  // Throws std::invalid_argument on n < 0, dim < 1, a NaN / negative threshold, a NaN or
  // infinite coordinate, or a weight that is negative or not finite.
  int cut(const double* points, int n, int dim, const double* weights, double threshold,
          Linkage method, int* labels);

  // Sizes the workspace for cuts of up to n points in dim dimensions, so that median and
  // centroid cuts (and single) of that size never allocate. Complete and average keep a
  // distance matrix of n (n - 1) / 2 doubles, grown on first use.
  void reserve(int n, int dim);

  // Full dendrogram in SciPy's format into Z: (n-1) x 4 rows [id_a, id_b, distance, size],
  // row-major; ids < n are points, id n + k is the cluster formed at row k. Rows are in
  // merge order (ascending except for median/centroid inversions). With weights
  // (multiplicities, > 0; used by Centroid and Average) the size column holds summed
  // weights. Allocates.
  void linkage(const double* points, int n, int dim, const double* weights, Linkage method,
               double* Z);

 private:
  struct Workspace;
  int cut_unique(const double* points, int n, int dim, const double* weights, double threshold,
                 Linkage method, int* labels, const int* order);
  int reserved_n_ = 0, reserved_dim_ = 1;
  std::unique_ptr<Workspace> ws_;
};

// Adaptive clustering threshold (the paper's Discussion: "a changeable threshold number
// based on the action size and the standard deviation of the actions value").
// points: n x dim scaled actions of [M], weights: numerosities (or nullptr), base: the
// fixed threshold, k: scale. Returns k * sigma * N^(-1 / (dim + 4)) clamped to
// [base / 4, 4 * base], sigma the weighted RMS per-dimension standard deviation and N the
// summed weight (Scott's bandwidth rule); base when n < 2. Allocates nothing.
double adaptive_threshold(const double* points, const double* weights, int n, int dim, double base,
                          double k);

}  // namespace xcsrr
