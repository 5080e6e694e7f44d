// SPDX-License-Identifier: MIT
// The genetic algorithm on an action set: its trigger, parent selection, crossover,
// mutation, insertion of the children (GA subsumption, identical rules) and action-set
// subsumption.
#include <algorithm>
#include <cmath>

#include "xcsrr/agent.hpp"

namespace xcsrr {

bool Agent::ga_due_for(const std::vector<int>& set) const {
  if (set.empty()) return false;
  if (p_.ga_trigger == GaTrigger::Periodic)
    return static_cast<double>(t_ - last_ga_) >= p_.theta_ga;
  double tsn = 0.0, n = 0.0;
  for (int s : set) {
    tsn += pop_.ts[s] * pop_.num[s];
    n += pop_.num[s];
  }
  return static_cast<double>(t_) - tsn / n > p_.theta_ga;
}

void Agent::gene_vector(int s, double* g) const {
  for (int i = 0; i < d_; ++i) {
    g[2 * i] = pop_.g1[i * pop_.cap + s];
    g[2 * i + 1] = pop_.g2[i * pop_.cap + s];
  }
  for (int k = 0; k < na_; ++k) g[2 * d_ + k] = pop_.act[s * na_ + k];
}

double Agent::gene_centre(double g1, double g2, int i) const {
  double lo, hi;
  pop_.decode(g1, g2, lo, hi);
  const double L = in_b_(i, 0), U = in_b_(i, 1);
  return 0.5 * (std::max(L, lo) + std::min(U, hi));
}

void Agent::run_ga(std::vector<int>& set, const std::vector<int>* mates) {
  // Trigger: XCS time stamps (default) or every theta_ga steps (the paper's wording).
  if (!ga_due_for(set)) return;
  last_ga_ = t_;
  ++last_.ga_runs;
  for (int s : set) pop_.ts[s] = static_cast<double>(t_);
  // mates (mate_trust): the second parent from the set's match set.
  const int p1 = select_parent(set);
  const int p2 = select_parent(mates && !mates->empty() ? *mates : set);
  Offspring o = copy_parents(p1, p2);
  if (rng_.uniform() < p_.chi) cross_over(o);
  // Each child's condition step: m, or (self-adaptive) its own parent's, perturbed first.
  for (int c = 0; c < 2; ++c)
    o.step[c] = pop_.mstep.empty() ? p_.m : adapt_step(pop_.mstep[o.parent[c]]);
  mutate_genes(ga_.genes1.data(), o.step[0]);
  mutate_genes(ga_.genes2.data(), o.step[1]);
  if (p_.ga_recentre) recentre_children(o);
  double* kids[2] = {ga_.genes1.data(), ga_.genes2.data()};
  const double* slopes[2] = {ga_.wbuf1.data(), ga_.wbuf2.data()};
  for (int c = 0; c < 2; ++c) {
    const double* g = kids[c];
    for (int i = 0; i < d_; ++i) {
      ga_.child_cond1[i] = g[2 * i];
      ga_.child_cond2[i] = g[2 * i + 1];
    }
    insert_child(ga_.child_cond1.data(), ga_.child_cond2.data(), g + 2 * d_, slopes[c], o.pred[c],
                 o.err[c], 0.1 * o.fit[c], o.step[c], set);
  }
  delete_until_fits();
}

int Agent::select_parent(const std::vector<int>& set) {
  if (p_.selection == Selection::Tournament) return tournament_parent(set);
  // Roulette wheel on fitness (uniform when every fitness is zero).
  double total = 0.0;
  for (int s : set) total += pop_.fit[s];
  if (total <= 0.0) return set[rng_.below(set.size())];
  double r = rng_.uniform() * total;
  for (int s : set) {
    r -= pop_.fit[s];
    if (r < 0.0) return s;
  }
  return set.back();
}

int Agent::tournament_parent(const std::vector<int>& set) {
  // Each micro-classifier enters with probability tau; best fitness per micro wins.
  // Rounds repeat while nobody entered; after kMaxRounds, the first member.
  constexpr int kMaxRounds = 1000;
  int best = -1;
  double bf = -1.0;
  for (int round = 0; best < 0 && round < kMaxRounds; ++round) {
    for (int s : set) {
      bool in = false;
      for (int k = 0; k < pop_.num[s] && !in; ++k) in = rng_.uniform() < p_.tau;
      if (in && pop_.fit[s] / pop_.num[s] > bf) {
        bf = pop_.fit[s] / pop_.num[s];
        best = s;
      }
    }
  }
  if (best < 0) best = set.front();
  return best;
}

Agent::Offspring Agent::copy_parents(int p1, int p2) {
  // The parents' slopes (action rows, then prediction slopes, then the prediction
  // offset) into ga_.wbuf1 / ga_.wbuf2, their genes into ga_.genes1 / ga_.genes2.
  const std::size_t nw = static_cast<std::size_t>(na_) * d_;
  std::copy_n(pop_.W.begin() + p1 * nw, nw, ga_.wbuf1.begin());
  std::copy_n(pop_.W.begin() + p2 * nw, nw, ga_.wbuf2.begin());
  std::copy_n(pop_.V.begin() + static_cast<std::size_t>(p1) * d_, d_, ga_.wbuf1.begin() + nw);
  std::copy_n(pop_.V.begin() + static_cast<std::size_t>(p2) * d_, d_, ga_.wbuf2.begin() + nw);
  ga_.wbuf1[nw + d_] = pop_.Q[p1];
  ga_.wbuf2[nw + d_] = pop_.Q[p2];
  double* c1 = ga_.genes1.data();
  double* c2 = ga_.genes2.data();
  gene_vector(p1, c1);
  gene_vector(p2, c2);
  // The parents' interval centres, where their linear models are anchored.
  for (int i = 0; i < d_ && p_.ga_recentre; ++i) {
    ga_.cen1[i] = gene_centre(c1[2 * i], c1[2 * i + 1], i);
    ga_.cen2[i] = gene_centre(c2[2 * i], c2[2 * i + 1], i);
  }
  Offspring o;
  o.parent[0] = p1;
  o.parent[1] = p2;
  for (int c = 0; c < 2; ++c) {
    const int p = o.parent[c];
    o.pred[c] = pop_.pred[p];
    o.err[c] = pop_.err[p];
    o.fit[c] = pop_.fit[p] / pop_.num[p];
  }
  return o;
}

void Agent::cross_over(Offspring& o) {
  // Two-point crossover over condition and action genes; the children share their
  // parents' mean prediction, error, fitness and prediction slopes.
  const int p1 = o.parent[0], p2 = o.parent[1];
  const int L = 2 * d_ + na_;
  const std::size_t nw = static_cast<std::size_t>(na_) * d_;
  o.crossed = true;
  std::uint64_t a = rng_.below(L + 1), b = rng_.below(L + 1);
  if (a > b) std::swap(a, b);
  o.xa = a;
  o.xb = b;
  for (std::uint64_t g = a; g < b; ++g) std::swap(ga_.genes1[g], ga_.genes2[g]);
  o.pred[0] = o.pred[1] = 0.5 * (pop_.pred[p1] + pop_.pred[p2]);
  for (int i = 0; i <= d_; ++i)
    ga_.wbuf1[nw + i] = ga_.wbuf2[nw + i] = 0.5 * (ga_.wbuf1[nw + i] + ga_.wbuf2[nw + i]);
  o.err[0] = o.err[1] = 0.5 * (pop_.err[p1] + pop_.err[p2]);
  o.fit[0] = o.fit[1] = 0.5 * (pop_.fit[p1] / pop_.num[p1] + pop_.fit[p2] / pop_.num[p2]);
}

double Agent::adapt_step(double parent_step) {
  // Log-normal self-adaptation (evolution strategies): the step of the lineages whose
  // children survive is selected with them. m is the coarsest step, covering's.
  const double s = parent_step * std::exp(p_.m_adapt * rng_.normal());
  return std::min(p_.m, std::max(std::min(p_.m_adapt_min, p_.m), s));
}

void Agent::mutate_genes(double* g, double m) {
  // Each condition gene moves by U(-m, m) of its range with probability mu, clamped.
  for (int i = 0; i < d_; ++i) {
    const double Lb = in_b_(i, 0), Ub = in_b_(i, 1), R = Ub - Lb;
    for (int h = 0; h < 2; ++h) {
      if (rng_.uniform() >= p_.mu) continue;
      double& v = g[2 * i + h];
      if (p_.m_decades > 0.0) {
        const double step = m * std::pow(10.0, -p_.m_decades * rng_.uniform());
        v += (rng_.uniform() < 0.5 ? -step : step) * R;
      } else {
        v += rng_.uniform(-m, m) * R;
      }
      if (p_.condition == Condition::CenterSpread && h == 1)
        v = std::min(R, std::max(0.0, v));
      else
        v = std::min(Ub, std::max(Lb, v));
    }
  }
  for (int k = 0; k < na_; ++k) {
    if (rng_.uniform() >= p_.mu) continue;
    const double Lb = act_b_(k, 0), Ub = act_b_(k, 1);
    double& v = g[2 * d_ + k];
    if (p_.action_levels >= 2) {
      // Discrete actions: another level, uniformly.
      const double step = (Ub - Lb) / (p_.action_levels - 1);
      const int cur = static_cast<int>(std::lround((v - Lb) / step));
      int nxt = static_cast<int>(rng_.below(p_.action_levels - 1));
      if (nxt >= cur) ++nxt;
      v = nxt == p_.action_levels - 1 ? Ub : Lb + nxt * step;
    } else {
      v = std::min(Ub, std::max(Lb, v + rng_.uniform(-p_.m_action, p_.m_action) * (Ub - Lb)));
    }
  }
}

void Agent::recentre_children(const Offspring& o) {
  // Each action's slope row goes with its action gene (a swapped gene brings its
  // parent's row); then every inherited linear model is re-anchored on the child's own
  // interval, so that it is the same function of x as in the parent it came from.
  auto swapped = [&](std::uint64_t g) { return g >= o.xa && g < o.xb; };
  for (int k = 0; k < na_; ++k)
    if (swapped(static_cast<std::uint64_t>(2 * d_ + k)))
      std::swap_ranges(ga_.wbuf1.begin() + k * d_, ga_.wbuf1.begin() + (k + 1) * d_,
                       ga_.wbuf2.begin() + k * d_);
  double* kids[2] = {ga_.genes1.data(), ga_.genes2.data()};
  double* slopes[2] = {ga_.wbuf1.data(), ga_.wbuf2.data()};
  const double* cen[2] = {ga_.cen1.data(), ga_.cen2.data()};
  for (int c = 0; c < 2; ++c) {
    double* g = kids[c];
    double* w = slopes[c];
    for (int i = 0; i < d_; ++i) ga_.cenc[i] = gene_centre(g[2 * i], g[2 * i + 1], i);
    // A linear model's change of value when its anchor moves from `from` to the child's.
    auto shift = [&](const double* slope, const double* from) {
      double v = 0.0;
      for (int i = 0; i < d_; ++i)
        v += slope[i] * (ga_.cenc[i] - from[i]) / (in_b_(i, 1) - in_b_(i, 0));
      return v;
    };
    if (p_.action_model == ActionModel::Linear)
      for (int k = 0; k < na_; ++k) {
        const std::uint64_t gk = static_cast<std::uint64_t>(2 * d_ + k);
        const int src = swapped(gk) ? 1 - c : c;
        const double Lb = act_b_(k, 0), Ub = act_b_(k, 1);
        g[gk] = std::min(Ub, std::max(Lb, g[gk] + shift(w + k * d_, cen[src])));
      }
    if (p_.prediction_model != PredictionModel::Constant) {
      const std::size_t nw = static_cast<std::size_t>(na_) * d_;
      double q = 0.0;
      const int np = o.crossed ? 2 : 1;
      for (int h = 0; h < np; ++h) {
        const int src = o.crossed ? h : c;
        const int par = o.parent[src];
        q += pop_.Q[par] + shift(pop_.V.data() + static_cast<std::size_t>(par) * d_, cen[src]);
      }
      w[nw + d_] = q / np;
    }
  }
}

int Agent::insert_child(const double* g1, const double* g2, const double* a, const double* w,
                        double p, double e, double f, double step, const std::vector<int>& set) {
  // Stage the child in a free slot to compare it with the population.
  const int s = pop_.alloc_slot();
  pop_.set_genes(s, g1, g2);
  for (int k = 0; k < na_; ++k) pop_.act[s * na_ + k] = a[k];
  std::copy_n(w, na_ * d_, pop_.W.begin() + static_cast<std::size_t>(s) * na_ * d_);
  std::copy_n(w + na_ * d_, d_, pop_.V.begin() + static_cast<std::size_t>(s) * d_);
  pop_.Q[s] = w[(na_ + 1) * d_];
  reset_gain(s);
  reset_payoff_model(s);
  pop_.best[s] = 1.0;
  if (!pop_.mstep.empty()) pop_.mstep[s] = step;
  pop_.index_add(s);
  pop_.pred[s] = p;
  pop_.err[s] = e;
  pop_.fit[s] = f;
  pop_.exp[s] = 0.0;
  pop_.ts[s] = static_cast<double>(t_);
  pop_.as[s] = 1.0;
  pop_.num[s] = 1;
  ++pop_.micro;
  // The staged child is dropped and q gains a micro-classifier instead.
  auto absorb = [&](int q) {
    --pop_.micro;
    pop_.num[s] = 0;
    pop_.free_slot(s);
    ++pop_.num[q];
    ++pop_.micro;
    return q;
  };
  // GA subsumption: an accurate, experienced, more general rule of the same action
  // cluster in the credited set (the GA's, not the current step's: with multi-step or
  // windowed credit they differ) absorbs the child.
  if (p_.ga_subsumption) {
    int best = -1;
    for (int q : set) {
      if (q == s || !pop_.alive[q]) continue;
      if (could_subsume(q) && pop_.more_general(q, s) && same_action(q, s)) {
        best = q;
        break;
      }
    }
    if (best >= 0) return absorb(best);
  }
  // An identical macro-classifier (the lowest such slot) gains numerosity instead.
  const int same = pop_.find_identical(s);
  if (same >= 0) return absorb(same);
  // A near rule of the action set absorbs it too: continuous mutation and crossover
  // rarely repeat a rule exactly, and each distinct child would split its niche's
  // experience (docs/algorithm.md).
  if (p_.absorb_radius > 0.0) {
    // m_adapt_absorb: the radius shrinks with the child's own step below m, so that a
    // lineage of fine steps refines a boundary instead of being absorbed.
    const double r = p_.m_adapt_absorb && !pop_.mstep.empty() && p_.m > 0.0
                         ? p_.absorb_radius * std::min(1.0, step / p_.m)
                         : p_.absorb_radius;
    const int near = near_rule(s, set, r);
    if (near >= 0) return absorb(near);
  }
  return s;
}

int Agent::near_rule(int s, const std::vector<int>& set, double radius) const {
  int best = -1;
  double best_d = 0.0;
  for (int q : set) {
    if (q == s || !pop_.alive[q]) continue;
    if (p_.action_levels >= 2 ? scaled_action_distance(q, s) > 0.0 : !same_action(q, s)) continue;
    if (p_.absorb_accurate && !could_subsume(q)) continue;
    // The largest move of a bound, in widths of q's interval (both within the bounds).
    double d = 0.0;
    for (int i = 0; i < d_ && d <= radius; ++i) {
      double lq, hq, ls, hs;
      bounded_interval(q, i, lq, hq);
      bounded_interval(s, i, ls, hs);
      const double w = std::max(hq - lq, 1e-6 * (in_b_(i, 1) - in_b_(i, 0)));
      d = std::max(d, std::max(std::fabs(ls - lq), std::fabs(hs - hq)) / w);
    }
    if (d <= radius && (best < 0 || d < best_d)) {
      best = q;
      best_d = d;
    }
  }
  return best;
}

bool Agent::could_subsume(int s) const {
  return pop_.exp[s] > p_.theta_sub && pop_.err[s] < epsilon_threshold();
}

double Agent::scaled_action_distance(int a, int b) const {
  double d2 = 0.0;
  for (int k = 0; k < na_; ++k) {
    const double e =
        (pop_.act[a * na_ + k] - pop_.act[b * na_ + k]) / (act_b_(k, 1) - act_b_(k, 0));
    d2 += e * e;
  }
  return std::sqrt(d2);
}

bool Agent::same_action(int a, int b) const {
  if (fitting_) return true;  // a supervised trial's [M] is one niche
  return scaled_action_distance(a, b) <= p_.cluster_threshold;
}

void Agent::do_action_set_subsumption(std::vector<int>& set) {
  // The most general accurate, experienced rule absorbs every more specific one.
  int best = -1;
  double best_vol = -1.0;
  for (int s : set) {
    if (!could_subsume(s)) continue;
    double vol = 0.0;
    for (int i = 0; i < d_; ++i)
      vol += (pop_.hi[i * pop_.cap + s] - pop_.lo[i * pop_.cap + s]) / (in_b_(i, 1) - in_b_(i, 0));
    if (vol > best_vol) {
      best_vol = vol;
      best = s;
    }
  }
  if (best < 0) return;
  std::size_t w = 0;
  for (std::size_t j = 0; j < set.size(); ++j) {
    const int s = set[j];
    if (s != best && pop_.more_general(best, s)) {
      pop_.num[best] += pop_.num[s];
      pop_.num[s] = 0;
      pop_.free_slot(s);
    } else {
      set[w++] = s;
    }
  }
  set.resize(w);
}

}  // namespace xcsrr
