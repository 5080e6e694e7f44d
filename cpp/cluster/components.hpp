// SPDX-License-Identifier: MIT
// Internal: median/centroid cut component by component. The components of the
// single-linkage graph at t are run on their own; merges inside one never depend on
// another, so the union of the runs is the run on the whole set as long as no center
// ever formed comes within t of a point or center of another component. Match sets are
// clumps of similar actions: the cost falls from the cube of the set's size to the sum
// of the clumps' cubes.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cluster/dense.hpp"
#include "cluster/generic_grid.hpp"
#include "cluster/grid.hpp"
#include "cluster/union_find.hpp"

namespace xcsrr::cluster_detail {

// Components up to this size are clustered by dense_centers (O(s^3) at worst), larger
// ones by generic_linkage_grid.
constexpr int kDenseMax = 64;

struct ComponentsWork {
  UnionFind groups;                         // components, then groups of components
  std::vector<int> cstart, members, cfill;  // members by group (counting sort), sizes
  std::vector<int> vcomp;                   // group of each point and formed center
  std::vector<double> vpts, lpts, lw;       // points and formed centers; one group's
  std::vector<std::uint8_t> cdirty;         // groups (by root) to run
  std::vector<double> opts;                 // centers kept from the previous round
  std::vector<int> ocomp;                   //   and their groups
  std::vector<int> sorder;                  // points in sweep order
  std::vector<double> sx, sp;               // sweep coordinate of sorder; its points
  std::vector<float> spf;                   //   and in single precision, for the screen
  std::vector<int> sbuf;                    // one point's candidates in the sweep
  std::vector<double> blo, bhi;             // box of each group (by root)
  std::vector<std::uint8_t> formed;         // group (by root) has its centers in vpts
  std::vector<std::uint8_t> gseen;          // group (by root) met in the sweep order
  std::vector<int> gorder, cand;            // groups by box along the axis; pairs to check
  std::vector<double> glo, ghi;             // their boxes in that order, by coordinate
  std::vector<std::uint8_t> gsingle;        //   and whether each is a single point
  std::vector<int> ccount, crow;            // formed centers by group (counting sort)
  void reserve(std::size_t n, std::size_t dim);
};

// The paths the components are run with.
struct ComponentPaths {
  DenseWork& dense;
  GenericGridWork& generic;
  Grid& grid;
};

// Cut of n distinct points into parent (reset to singletons by the caller; a merged
// cluster's root is its lowest member). order: the points sorted along axis (then pairs
// are found by a sweep), or nullptr (then on the grid). Returns false, with parent reset
// to singletons, when one component holds most of the set or the check keeps failing.
bool components_cut(const double* points, int n, int dim, const double* w, double t, bool median,
                    const int* order, int axis, ComponentsWork& ws, ComponentPaths paths,
                    UnionFind& parent);

}  // namespace xcsrr::cluster_detail
