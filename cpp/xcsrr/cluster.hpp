// SPDX-License-Identifier: MIT
#pragma once
#include <Eigen/Core>
#include <cstdint>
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
// Rows are in merge order (ascending except for median/centroid inversions).
RowMatrix linkage(const Eigen::Ref<const RowMatrix>& points, Linkage method);
// The same with weights (multiplicities, > 0) used by Centroid and Average; the size
// column then holds summed weights.
RowMatrix linkage(const Eigen::Ref<const RowMatrix>& points, Linkage method,
                  const double* weights);

// Threshold cut with a reusable workspace: no heap allocation once warmed up to the
// largest (n, dim) seen. Produces the partition of SciPy's
// fcluster(linkage(points, method), threshold, criterion="distance"): two points share
// a cluster iff they are joined at a height <= threshold.
// Merge rule everywhere: the nearest pair of clusters; exact ties go to the pair whose
// lowest member indices (i, j), i < j, are lexicographically smallest.
class Clusterer {
 public:
  Clusterer() = default;
  // The workspace holds no state between cuts: a copy gets a fresh workspace of the
  // same reserved size (so a copied agent's step allocates nothing either).
  Clusterer(const Clusterer& o) { reserve(o.reserved_n_, o.reserved_dim_); }
  Clusterer& operator=(const Clusterer& o) {
    if (this != &o) reserve(o.reserved_n_, o.reserved_dim_);
    return *this;
  }
  // points: n rows of dim doubles, row-major. weights: n multiplicities or nullptr
  // (used by Centroid and Average; ignored by Median, Single, Complete).
  // labels: n outputs in [0, k), numbered by first appearance. Returns k.
  // Throws std::invalid_argument on n < 0, dim < 1 or a NaN / negative threshold.
  int cut(const double* points, int n, int dim, const double* weights, double threshold,
          Linkage method, int* labels);

  // Sizes the workspace for cuts of up to n points in dim dimensions, so that median and
  // centroid cuts (and single) of that size never allocate. Complete and average keep a
  // distance matrix of n (n - 1) / 2 doubles, grown on first use.
  void reserve(int n, int dim);

  // Full dendrogram into Z ((n-1) x 4, row-major, SciPy format).
  void linkage(const double* points, int n, int dim, const double* weights, Linkage method,
               double* Z);

 private:
  // order: the points sorted along sweep_axis_; nullptr where no sweep runs (fewer than
  // kDirectDenseMax or more than kSweepMax points, or a method without components).
  int cut_unique(const double* points, int n, int dim, const double* weights, double threshold,
                 Linkage method, int* labels, const int* order);
  int reserved_n_ = 0, reserved_dim_ = 1;
  // Component path: union-find, members by component, points and formed centers.
  std::vector<int> cparent_, cstart_, members_, cfill_, vcomp_;
  std::vector<double> vpts_, lpts_, lw_;
  // Regrouping: groups to run again (by root), centers kept from the previous round.
  std::vector<std::uint8_t> cdirty_;
  std::vector<double> opts_;
  std::vector<int> ocomp_;
  std::vector<int> sorder_, corder_, uorder_;  // sweep orders along the sweep axis
  std::vector<double> sx_;
  struct Keyed {
    double key;
    int i;
  };
  std::vector<Keyed> keyed_;  // distinct points with their sweep coordinate, for the sort
  std::vector<Keyed> sorted_;  // sort_keyed's output
  std::vector<int> bucket_, bstart_;
  void sort_keyed(double t);
  int sweep_axis_ = 0;        // coordinate of the sweep (the widest one of the set)
  // Duplicate removal: open-addressing table of groups, group of each point, the
  // representative (lowest index) of each group, labels of the groups.
  std::vector<int> htab_;
  std::vector<int> uid_, rep_, ulabels_;
  std::vector<double> upoints_, uweights_;
  // One candidate merge in a heap: key (d, s1, s2); c owns it, stamp tells if current.
  struct Entry {
    double d;
    int s1, s2;
    int c;
    std::uint32_t stamp;
  };
  template <class OnMerge>
  void run(const double* points, int n, int dim, const double* weights, double threshold,
           Linkage method, OnMerge&& merge);
  template <class OnMerge>
  void centers_1d(const double* x, int n, const double* w, double t, bool median,
                  OnMerge&& merge);
  template <class OnMerge>
  void centers_dense(const double* points, int n, int dim, const double* w, double t,
                     bool median, OnMerge&& merge);
  static int widest_axis(const double* points, int n, int dim);
  void sweep_order(const double* points, int n, int dim, const int* order);
  bool components_cut(const double* points, int n, int dim, const double* w, double t,
                      bool median, const int* order);
  template <class Find>
  int runs_independent(const double* points, int n, int dim, const double* w, double t,
                        bool median, double window, bool swept, bool rerun, Find&& cfind);
  template <class OnMerge>
  void centers_grid(const double* points, int n, int dim, const double* w, double t,
                    bool median, OnMerge&& merge);
  template <class OnMerge>
  void dense(const double* points, int n, int dim, const double* w, double t, Linkage method,
             OnMerge&& merge);
  void single_cut(const double* points, int n, int dim, double t);
  void grid_build(const double* points, int n, int dim, double t);
  void grid_insert(int i, const double* p);
  void grid_remove(int i);
  template <class F>
  void grid_visit(const double* p, F&& f) const;
  void heap_push(const Entry& e, int n);
  Entry heap_pop();
  static bool entry_after(const Entry& x, const Entry& y);
  void nearest_after(int i, int n);
  int find(int i);

  // Cluster state, indexed by slot (the lowest member index) or sorted position.
  std::vector<double> centers_;
  std::vector<double> size_;
  std::vector<std::uint8_t> alive_;
  std::vector<std::uint32_t> ver_, stamp_, nnver_;
  std::vector<int> nn_, order_, left_, right_, slot_;
  std::vector<double> nnd_;
  std::vector<double> dist_;  // condensed distance matrix (complete, average)
  std::vector<Entry> heap_;
  // Grid of cells of side >= threshold over the first g coordinates (array or hashed).
  int g_ = 0;
  double h_ = 1.0;
  double lo_[3] = {0, 0, 0};
  std::vector<int> cell_, head_, next_, prev_;
  unsigned mask_ = 0;
  bool dense_ = false;         // cells in an array (else hashed)
  int gcells_[3] = {1, 1, 1};  // cells per grid axis (array cells)
  std::vector<int> gstart_, gcell_, gitem_;  // grid_fill: cell starts, cells, sorted points
  void grid_fill(const double* points, int n, int dim, double t);
  template <class F>
  void grid_visit_filled(const double* p, F&& f) const;
  int grid_coord(double v, int k) const;
  void grid_cell(const double* p, int* c) const;
  void grid_around(const double* p, int* lo, int* hi) const;
  unsigned grid_bucket(const int* c) const;
  // Union-find and output bookkeeping.
  std::vector<int> parent_;
  std::vector<int> relabel_;
  std::vector<int> id_;
};

// Adaptive clustering threshold (the paper's Discussion: "a changeable threshold number
// based on the action size and the standard deviation of the actions value").
// points: n x dim scaled actions of [M], weights: numerosities (or nullptr), base: the
// fixed threshold, k: scale. Returns k * sigma * N^(-1 / (dim + 4)) clamped to
// [base / 4, 4 * base], sigma the weighted RMS per-dimension standard deviation and N the
// summed weight (Scott's bandwidth rule); base when n < 2. Allocates nothing.
double adaptive_threshold(const double* points, const double* weights, int n, int dim,
                          double base, double k);

}  // namespace xcsrr
