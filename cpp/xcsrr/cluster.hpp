// SPDX-License-Identifier: MIT
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace xcsrr {

// Agglomerative linkage methods; Median is the paper's "merge the two nearest points
// into one point at their mean" (SciPy's WPGMC), the default.
enum class Linkage { Median = 0, Centroid = 1, Single = 2, Complete = 3, Average = 4 };

Linkage linkage_from_string(const std::string& name);  // throws std::invalid_argument
const char* linkage_name(Linkage method);

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Full dendrogram in SciPy's format: (n-1) x 4 rows [id_a, id_b, distance, size],
// ids < n are points, id n + k is the cluster formed at row k. Euclidean distances.
RowMatrix linkage(const Eigen::Ref<const RowMatrix>& points, Linkage method);

// Threshold cut with a reusable workspace: no heap allocation once warmed up to the
// largest (n, dim) seen. Produces the partition of SciPy's
// fcluster(linkage(points, method), threshold, criterion="distance"): two points share
// a cluster iff they are joined at a height <= threshold.
class Clusterer {
 public:
  // points: n rows of dim doubles, row-major. weights: n multiplicities or nullptr
  // (used by Centroid and Average; ignored by Median, Single, Complete).
  // labels: n outputs in [0, k), numbered by first appearance. Returns k.
  int cut(const double* points, int n, int dim, const double* weights, double threshold,
          Linkage method, int* labels);

 private:
  std::vector<double> centers_;   // n x dim cluster representatives
  std::vector<double> size_;      // cluster weights
  std::vector<double> dist_;      // n x n pairwise distances (naive path)
  std::vector<int> parent_;       // union-find over points
  std::vector<int> active_;
  std::vector<int> relabel_;
};

}  // namespace xcsrr

namespace xcsrr {

// Adaptive clustering threshold (the paper's Discussion: "a changeable threshold number
// based on the action size and the standard deviation of the actions value").
// points: n x dim scaled actions of [M], weights: numerosities (or nullptr), base: the
// fixed threshold, k: scale. Returns the threshold to cut at.
double adaptive_threshold(const double* points, const double* weights, int n, int dim,
                          double base, double k);

}  // namespace xcsrr
