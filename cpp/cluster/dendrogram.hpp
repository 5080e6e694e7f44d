// SPDX-License-Identifier: MIT
// Internal: SciPy's order of a dendrogram of a reducible method.
#pragma once

namespace xcsrr::cluster_detail {

// Z: n - 1 rows [id_a, id_b, height, size] in merge order. Sorts the rows by height
// (stable) and renumbers the clusters as SciPy does (its argsort then label()); size
// columns are summed weights (weights or ones). Nothing changes when the rows are sorted.
void sort_and_label(double* Z, int n, const double* weights);

}  // namespace xcsrr::cluster_detail
