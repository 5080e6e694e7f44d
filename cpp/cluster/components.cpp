// SPDX-License-Identifier: MIT
#include "cluster/components.hpp"

#include <algorithm>
#include <numeric>

#include "cluster/kernels.hpp"

namespace xcsrr::cluster_detail {

namespace {

// A component of more than kDenseMax points and 3/4 of the set: the whole set goes to the
// grid path (the split would save little and the check would add to it).
inline bool too_large(int size, int n) { return size > kDenseMax && 4 * size > 3 * n; }
// Rounds of regrouping after a clash before the whole set goes to the grid path.
constexpr int kRegroupRounds = 4;
enum RunStatus { kRunsOk = 0, kClash = 1, kGroupTooLarge = 2 };

// The points in sweep order, with their coordinate on the sweep axis (sx).
void sweep_order(const double* points, int n, int dim, const int* order, int axis,
                 ComponentsWork& ws) {
  ws.sorder.assign(order, order + n);
  ws.sx.resize(n);
  for (int r = 0; r < n; ++r)
    ws.sx[r] = points[static_cast<std::size_t>(ws.sorder[r]) * dim + axis];
}

// Members of each group (named by its root) in index order, by counting sort, into
// cstart/members; vcomp[i] = group of point i. Returns false when a group is too large.
bool group_members(int n, ComponentsWork& ws) {
  auto& cstart = ws.cstart;
  ws.vcomp.resize(n);
  cstart.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) ++cstart[(ws.vcomp[i] = ws.groups.find(i)) + 1];
  for (int i = 0; i < n; ++i) cstart[i + 1] += cstart[i];
  ws.members.resize(n);
  ws.cfill.assign(cstart.begin(), cstart.end() - 1);
  for (int i = 0; i < n; ++i) ws.members[ws.cfill[ws.vcomp[i]]++] = i;
  for (int r = 0; r < n; ++r)
    if (too_large(cstart[r + 1] - cstart[r], n)) return false;
  return true;
}

// Runs every dirty group on its own into parent; vpts/vcomp get the points, then the
// centers kept from the previous round (rerun), then every center formed.
void run_groups(const double* points, int n, int dim, const double* w, double t, bool median,
                bool rerun, ComponentsWork& ws, ComponentPaths paths, UnionFind& parent) {
  auto& vcomp = ws.vcomp;
  auto& vpts = ws.vpts;
  const auto& cstart = ws.cstart;
  const auto& cdirty = ws.cdirty;
  vpts.assign(points, points + static_cast<std::size_t>(n) * dim);
  if (rerun) {
    for (int i = 0; i < n; ++i)
      if (cdirty[vcomp[i]]) parent.link(i, i);
    for (std::size_t c = 0; c < ws.ocomp.size(); ++c) {
      const int r = ws.groups.find(ws.ocomp[c]);
      if (cdirty[r]) continue;
      vpts.insert(vpts.end(), ws.opts.begin() + c * dim, ws.opts.begin() + (c + 1) * dim);
      vcomp.push_back(r);
    }
  }
  for (int r = 0; r < n; ++r) {
    const int s = cstart[r + 1] - cstart[r];
    if (s < 2 || !cdirty[r]) continue;
    const int* mem = &ws.members[cstart[r]];
    auto record = [&](int a, int b, double, const double* c) {
      parent.link(mem[b], mem[a]);
      vpts.insert(vpts.end(), c, c + dim);
      vcomp.push_back(r);
    };
    if (s == 2) {
      // A pair within t: one merge into its (weighted) mean, as the dense path does it.
      ws.lpts.assign(points + static_cast<std::size_t>(mem[0]) * dim,
                     points + static_cast<std::size_t>(mem[0] + 1) * dim);
      const double wa = w ? w[mem[0]] : 1.0, wb = w ? w[mem[1]] : 1.0;
      merge_center(ws.lpts.data(), points + static_cast<std::size_t>(mem[1]) * dim, dim,
                   median ? 0.5 : wb / (wa + wb));
      parent.link(mem[1], mem[0]);
      vpts.insert(vpts.end(), ws.lpts.begin(), ws.lpts.end());
      vcomp.push_back(r);
      continue;
    }
    ws.lpts.resize(static_cast<std::size_t>(s) * dim);
    ws.lw.resize(s);
    for (int q = 0; q < s; ++q) {
      std::copy(points + static_cast<std::size_t>(mem[q]) * dim,
                points + static_cast<std::size_t>(mem[q] + 1) * dim,
                ws.lpts.begin() + static_cast<std::size_t>(q) * dim);
      ws.lw[q] = w ? w[mem[q]] : 1.0;
    }
    const double* lw = w ? ws.lw.data() : nullptr;
    if (s <= kDenseMax) {
      dense_centers(ws.lpts.data(), s, dim, lw, t, median, paths.dense, record);
    } else {
      // A large component: the grid path on its own.
      generic_linkage_grid(ws.lpts.data(), s, dim, lw, t, median, paths.generic, paths.grid,
                           record);
    }
  }
}

// The check: no formed center (vpts rows n..) within t of anything of another group.
// Unites every clashing pair of groups and marks them dirty (cdirty cleared first).
// Returns whether any clashed.
bool check_groups(int n, int dim, double t, double window, bool swept, int axis, ComponentsWork& ws,
                  ComponentPaths paths) {
  const Within within(t);
  const auto& vcomp = ws.vcomp;
  const auto& vpts = ws.vpts;
  auto& cdirty = ws.cdirty;
  std::fill(cdirty.begin(), cdirty.end(), 0);
  const int nv = static_cast<int>(vcomp.size());
  if (nv == n) return false;
  auto near_other = [&](int i, int j) {
    return vcomp[j] != vcomp[i] && within(&vpts[static_cast<std::size_t>(i) * dim],
                                          &vpts[static_cast<std::size_t>(j) * dim], dim);
  };
  bool clash = false;
  auto unite = [&](int i, int j) {
    const int a = ws.groups.find(vcomp[i]), b = ws.groups.find(vcomp[j]);
    ws.groups.join_roots(a, b);
    cdirty[a] = cdirty[b] = 1;
    clash = true;
  };
  if (swept) {
    // Formed centers along the sweep axis; each against the points (sorted in sorder)
    // and the later centers within the window.
    const int m = nv - n;
    auto& corder = ws.corder;
    const auto& sx = ws.sx;
    corder.resize(m);
    std::iota(corder.begin(), corder.end(), n);
    const int ax = axis;
    std::sort(corder.begin(), corder.end(), [&](int a, int b) {
      return vpts[static_cast<std::size_t>(a) * dim + ax] <
             vpts[static_cast<std::size_t>(b) * dim + ax];
    });
    for (int r = 0; r < m; ++r) {
      const int i = corder[r];
      const double xi = vpts[static_cast<std::size_t>(i) * dim + ax];
      int q =
          static_cast<int>(std::lower_bound(sx.begin(), sx.begin() + n, xi - window) - sx.begin());
      for (; q < n && sx[q] <= xi + window; ++q)
        if (near_other(i, ws.sorder[q])) unite(i, ws.sorder[q]);
      for (int u = r + 1; u < m; ++u) {
        const int j = corder[u];
        if (!(vpts[static_cast<std::size_t>(j) * dim + ax] - xi <= window)) break;
        if (near_other(i, j)) unite(i, j);
      }
    }
  } else {
    paths.grid.fill(vpts.data(), nv, dim, t);
    for (int i = n; i < nv; ++i)
      paths.grid.visit_filled(&vpts[static_cast<std::size_t>(i) * dim], [&](int j) {
        if (near_other(i, j)) unite(i, j);
      });
  }
  return clash;
}

// One round: runs every dirty group of ws.groups on its own, then checks that no formed
// center comes within t of another group. Returns kRunsOk, kGroupTooLarge (nothing run),
// or kClash after uniting every clashing pair of groups.
RunStatus runs_independent(const double* points, int n, int dim, const double* w, double t,
                           bool median, double window, bool swept, int axis, bool rerun,
                           ComponentsWork& ws, ComponentPaths paths, UnionFind& parent) {
  // On a rerun, the centers of the groups that did not change are kept.
  if (rerun) {
    ws.opts.assign(ws.vpts.begin() + static_cast<std::size_t>(n) * dim, ws.vpts.end());
    ws.ocomp.assign(ws.vcomp.begin() + n, ws.vcomp.end());
  }
  if (!group_members(n, ws)) return kGroupTooLarge;
  run_groups(points, n, dim, w, t, median, rerun, ws, paths, parent);
  return check_groups(n, dim, t, window, swept, axis, ws, paths) ? kClash : kRunsOk;
}

}  // namespace

void ComponentsWork::reserve(std::size_t n, std::size_t dim) {
  groups.reserve(2 * n + 1);
  for (auto* v : {&members, &cfill, &vcomp, &ocomp}) v->reserve(2 * n + 1);
  cdirty.reserve(n);
  opts.reserve(2 * n * dim);
  cstart.reserve(n + 1);
  sorder.reserve(2 * n);
  corder.reserve(n);
  sx.reserve(2 * n);
  vpts.reserve(2 * n * dim);
  lpts.reserve(n * dim);
  lw.reserve(n);
}

bool components_cut(const double* points, int n, int dim, const double* w, double t, bool median,
                    const int* order, int axis, ComponentsWork& ws, ComponentPaths paths,
                    UnionFind& parent) {
  // Components: union-find over pairs within t.
  UnionFind& groups = ws.groups;
  groups.reset(n);
  ws.cfill.assign(n, 1);  // component sizes, by root
  int largest = 1;
  bool giant = false;  // one component holds most of the set: stop looking
  const Within within(t);
  auto join = [&](int i, int j) {
    if (!within(points + static_cast<std::size_t>(i) * dim,
                points + static_cast<std::size_t>(j) * dim, dim))
      return;
    const int a = groups.find(i), b = groups.find(j);
    if (a == b) return;
    const int lo = std::min(a, b), hi = std::max(a, b);
    groups.link(hi, lo);
    ws.cfill[lo] += ws.cfill[hi];
    largest = std::max(largest, ws.cfill[lo]);
    giant = too_large(largest, n);
  };
  // The components do not depend on the order in which the pairs are joined.
  // The sweep window is a little wider than t, so rounding never hides a pair.
  const double window = t + 1e-9 * t;
  const bool swept = order != nullptr;
  if (swept) {
    sweep_order(points, n, dim, order, axis, ws);
    for (int r = 0; r < n && !giant; ++r)
      for (int q = r + 1; q < n; ++q) {
        if (!(ws.sx[q] - ws.sx[r] <= window)) break;
        join(ws.sorder[r], ws.sorder[q]);
      }
  } else {
    paths.grid.fill(points, n, dim, t);
    for (int i = 0; i < n && !giant; ++i)
      paths.grid.visit_filled(points + static_cast<std::size_t>(i) * dim, [&](int j) {
        if (j > i) join(i, j);
      });
  }
  // One component holding most of the set: nothing to gain from the split.
  if (giant) return false;
  // A clash joins the two components into one group, which is run again: groups that are
  // unions of components are as independent as the components themselves.
  ws.cdirty.assign(n, 1);  // groups (by root) to run: all at first, then the united ones
  for (int round = 0; round < kRegroupRounds; ++round) {
    const RunStatus status = runs_independent(points, n, dim, w, t, median, window, swept, axis,
                                              round > 0, ws, paths, parent);
    if (status == kRunsOk) return true;
    if (status == kGroupTooLarge) break;
  }
  parent.reset(n);
  return false;
}

}  // namespace xcsrr::cluster_detail
