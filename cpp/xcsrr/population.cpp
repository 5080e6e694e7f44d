// SPDX-License-Identifier: MIT
#include "xcsrr/population.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/hash.hpp"

namespace xcsrr {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kUnindexed = -2;  // hprev_ of a slot outside the gene index
}  // namespace

void Population::allocate(int capacity, int n_inputs, int n_actions, Condition cond) {
  cap = capacity;
  d = n_inputs;
  na = n_actions;
  condition = cond;
  const std::size_t cd = static_cast<std::size_t>(cap) * d;
  g1.assign(cd, 0.0);
  g2.assign(cd, 0.0);
  lo.assign(cd, kInf);
  hi.assign(cd, -kInf);
  act.assign(static_cast<std::size_t>(cap) * na, 0.0);
  W.assign(static_cast<std::size_t>(cap) * na * d, 0.0);
  V.assign(static_cast<std::size_t>(cap) * d, 0.0);
  Q.assign(cap, 0.0);
  best.assign(cap, 1.0);
  for (auto* v : {&pred, &err, &fit, &exp, &ts, &as}) v->assign(cap, 0.0);
  num.assign(cap, 0);
  alive.assign(cap, 0);
  gen.assign(cap, 0);
  free.reserve(cap);
  const std::size_t buckets = hash_buckets(2 * static_cast<std::size_t>(cap));
  hhead_.assign(buckets, -1);
  hnext_.assign(cap, -1);
  hprev_.assign(cap, kUnindexed);
  hval_.assign(cap, 0);
}

void Population::clear() {
  std::fill(lo.begin(), lo.end(), kInf);
  std::fill(hi.begin(), hi.end(), -kInf);
  std::fill(alive.begin(), alive.end(), 0);
  std::fill(num.begin(), num.end(), 0);
  std::fill(fit.begin(), fit.end(), 0.0);
  std::fill(as.begin(), as.end(), 0.0);
  std::fill(hhead_.begin(), hhead_.end(), -1);
  std::fill(hprev_.begin(), hprev_.end(), kUnindexed);
  free.clear();
  for (int s = cap - 1; s >= 0; --s) free.push_back(s);
  alive_count = 0;
  micro = 0;
  hw = 0;
}

int Population::alloc_slot() {
  if (free.empty()) throw std::logic_error("population capacity exhausted");
  const int s = free.back();
  free.pop_back();
  alive[s] = 1;
  ++alive_count;
  hw = std::max(hw, s + 1);
  return s;
}

void Population::free_slot(int s) {
  index_remove(s);
  alive[s] = 0;
  fit[s] = 0.0;
  as[s] = 0.0;
  ++gen[s];
  num[s] = 0;
  for (int i = 0; i < d; ++i) {
    lo[i * cap + s] = kInf;
    hi[i * cap + s] = -kInf;
  }
  free.push_back(s);
  --alive_count;
}

void Population::decode(double a, double b, double& l, double& h) const {
  if (condition == Condition::CenterSpread) {
    l = a - std::fabs(b);
    h = a + std::fabs(b);
  } else {
    l = std::min(a, b);
    h = std::max(a, b);
  }
}

void Population::set_genes(int s, const double* a, const double* b) {
  for (int i = 0; i < d; ++i) {
    double x = a[i], y = b[i];
    if (condition == Condition::LowerUpper && x > y) std::swap(x, y);
    if (condition == Condition::CenterSpread) y = std::fabs(y);
    g1[i * cap + s] = x;
    g2[i * cap + s] = y;
    decode(x, y, lo[i * cap + s], hi[i * cap + s]);
  }
}

void Population::remove_micro(int s) {
  --num[s];
  --micro;
  if (num[s] == 0) free_slot(s);
}

void Population::filter_valid(std::vector<int>& set, const std::vector<std::uint32_t>& gens) const {
  std::size_t w = 0;
  for (std::size_t i = 0; i < set.size(); ++i)
    if (valid(set[i], gens[i])) set[w++] = set[i];
  set.resize(w);
}

bool Population::more_general(int g, int s) const {
  bool strictly = false;
  for (int i = 0; i < d; ++i) {
    const double lg = lo[i * cap + g], hg = hi[i * cap + g];
    const double ls = lo[i * cap + s], hs = hi[i * cap + s];
    if (lg > ls || hg < hs) return false;
    if (lg < ls || hg > hs) strictly = true;
  }
  return strictly;
}

// ---- gene index --------------------------------------------------------------------

std::uint64_t Population::gene_hash(int s) const {
  ValueHash h;
  for (int i = 0; i < d; ++i) {
    h.add(g1[i * cap + s]);
    h.add(g2[i * cap + s]);
  }
  for (int k = 0; k < na; ++k) h.add(act[s * na + k]);
  return h.h;
}

bool Population::same_genes(int q, int s) const {
  for (int i = 0; i < d; ++i)
    if (g1[i * cap + q] != g1[i * cap + s] || g2[i * cap + q] != g2[i * cap + s]) return false;
  for (int k = 0; k < na; ++k)
    if (act[q * na + k] != act[s * na + k]) return false;
  return true;
}

void Population::index_add(int s) {
  hval_[s] = gene_hash(s);
  const std::size_t b = hval_[s] & (hhead_.size() - 1);
  hprev_[s] = -1;
  hnext_[s] = hhead_[b];
  if (hhead_[b] >= 0) hprev_[hhead_[b]] = s;
  hhead_[b] = s;
}

void Population::index_remove(int s) {
  if (hprev_[s] == kUnindexed) return;
  if (hprev_[s] >= 0)
    hnext_[hprev_[s]] = hnext_[s];
  else
    hhead_[hval_[s] & (hhead_.size() - 1)] = hnext_[s];
  if (hnext_[s] >= 0) hprev_[hnext_[s]] = hprev_[s];
  hnext_[s] = -1;
  hprev_[s] = kUnindexed;
}

void Population::rebuild_index() {
  hw = 0;
  for (int s = 0; s < cap; ++s)
    if (alive[s]) hw = s + 1;
  std::fill(hhead_.begin(), hhead_.end(), -1);
  std::fill(hprev_.begin(), hprev_.end(), kUnindexed);
  for (int s = cap - 1; s >= 0; --s)
    if (alive[s]) index_add(s);
}

int Population::find_identical(int s) const {
  int same = -1;
  for (int q = hhead_[hval_[s] & (hhead_.size() - 1)]; q >= 0; q = hnext_[q])
    if (q != s && hval_[q] == hval_[s] && same_genes(q, s) && (same < 0 || q < same)) same = q;
  return same;
}

}  // namespace xcsrr
