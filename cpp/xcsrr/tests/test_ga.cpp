// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "support.hpp"

using namespace xcsrr;
using test::put;
using test::quiet_params;
using test::unit_bounds;

namespace {
Params ga_params() {
  Params p = quiet_params();
  p.ga_trigger = GaTrigger::Periodic;
  p.theta_ga = 0.0;  // a GA on every credit
  return p;
}
// GA subsumption on, children by mutation of every condition gene only.
Params subsumption_params() {
  Params p = ga_params();
  p.chi = 0.0;
  p.mu = 1.0;
  p.m_action = 0.0;
  p.ga_subsumption = true;
  return p;
}
void step(Agent& a, double r, int d = 1) {
  std::vector<double> x(d, 0.3);
  a.act(x.data(), false, true);
  a.reward(r, true);
}
std::vector<int> slots(const Agent& a) {
  std::vector<int> out;
  for (int s = 0; s < a.capacity(); ++s)
    if (a.alive(s)) out.push_back(s);
  return out;
}
}  // namespace

TEST_CASE("the time-stamp trigger waits theta_ga steps of the set's mean stamp") {
  Params p = quiet_params();
  p.theta_ga = 3.0;
  p.chi = 0.0;
  p.mu = 0.0;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.0, 1.0, {0.5});
  int runs = 0;
  for (int t = 1; t <= 8; ++t) {
    const double x[1] = {0.3};
    a.act(x, false, true);
    a.reward(3.0, true);
    runs += a.last_stats().ga_runs;
  }
  CHECK(runs == 2);  // at t = 4 (4 - 0 > 3) and t = 8 (8 - 4 > 3)
}

TEST_CASE("unmutated children of one rule are absorbed into it") {
  Params p = ga_params();
  p.chi = 0.0;
  p.mu = 0.0;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  const int s = put(a, 0.0, 1.0, {0.5}, 10.0, 0.0, 0.5);
  step(a, 10.0);
  CHECK(a.last_stats().ga_runs == 1);
  CHECK(a.numerosity(s) == 3);
  CHECK(a.macro_size() == 1);
  CHECK(a.micro_size() == 3);
}

TEST_CASE("children inherit prediction and error and get a tenth of the parent's fitness") {
  Params p = ga_params();
  p.chi = 0.0;
  p.mu = 1.0;
  p.m_action = 0.3;
  Agent a(p, unit_bounds(1), unit_bounds(1), 2);
  const int s = put(a, 0.0, 1.0, {0.5}, 10.0, 0.0, 0.5, 0.0, 1.0, 2);
  step(a, 10.0);
  const double fpar = 0.5 + 0.15 * (1.0 - 0.5);
  CHECK(a.fitness(s) == doctest::Approx(fpar));
  int kids = 0;
  for (int c : slots(a)) {
    if (c == s) continue;
    ++kids;
    CHECK(a.prediction(c) == 10.0);
    CHECK(a.error(c) == 0.0);
    CHECK(a.fitness(c) == doctest::Approx(0.1 * fpar / 2));  // per micro-classifier
    CHECK(a.experience(c) == 0.0);
    CHECK(a.numerosity(c) == 1);
  }
  CHECK(kids == 2);
}

TEST_CASE("crossover children share the mean of their parents' predictions") {
  std::set<double> seen;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    Params p = ga_params();
    p.chi = 1.0;
    p.mu = 1.0;
    Agent a(p, unit_bounds(1), unit_bounds(1), seed);
    const int A = put(a, 0.0, 1.0, {0.50}, 10.0, 0.0, 0.5, 10.0);
    const int B = put(a, 0.0, 1.0, {0.52}, 0.0, 0.0, 0.5, 10.0);
    step(a, 10.0);  // A stays 10, B moves to 1.5
    std::vector<double> kids;
    for (int c : slots(a))
      if (c != A && c != B) kids.push_back(a.prediction(c));
    for (double v : kids) seen.insert(v);
    if (kids.size() == 2) CHECK(kids[0] == kids[1]);
  }
  CHECK(seen.count(0.5 * (10.0 + 1.5)) == 1);  // two different parents averaged
  for (double v : seen) CHECK((v == 10.0 || v == 1.5 || v == 5.75));
}

namespace {
// A slot's linear action k and linear prediction at x (raw, unclipped).
double centre(const Agent& a, int s, int i) {
  return 0.5 * (std::max(0.0, a.lower(s, i)) + std::min(1.0, a.upper(s, i)));
}
double linear_action(const Agent& a, int s, int k, const std::vector<double>& x) {
  double v = a.action(s, k);
  for (int i = 0; i < a.n_inputs(); ++i) v += a.slope(s, k, i) * (x[i] - centre(a, s, i));
  return v;
}
double linear_prediction(const Agent& a, int s, const std::vector<double>& x) {
  double v = a.prediction_offset(s);
  for (int i = 0; i < a.n_inputs(); ++i) v += a.prediction_slope(s, i) * (x[i] - centre(a, s, i));
  return v;
}
// Linear actions and predictions, children by crossover with probability chi and
// mutation of each condition gene with probability mu.
Params linear_ga_params(double chi, double mu, bool recentre) {
  Params p = ga_params();
  p.chi = chi;
  p.mu = mu;
  p.ga_recentre = recentre;
  p.action_model = ActionModel::Linear;
  p.cluster_by = ClusterBy::Offset;
  p.prediction_model = PredictionModel::Linear;
  p.m = 0.2;
  p.m_action = 0.0;  // action genes move only by the re-centring
  return p;
}
}  // namespace

TEST_CASE("mutated children keep their parent's linear action and prediction as functions of x") {
  const std::vector<double> probe = {0.9, 0.05};
  int moved = 0;
  for (bool recentre : {true, false}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      Agent a(linear_ga_params(0.0, 1.0, recentre), unit_bounds(2), unit_bounds(2), seed);
      const int s = put(a, 0.2, 0.6, {0.5, 0.4}, 8.0, 0.0, 0.5, 10.0);
      a.set_slope(s, 0, 0, 0.4);
      a.set_slope(s, 0, 1, -0.2);
      a.set_slope(s, 1, 0, 0.1);
      a.set_prediction_slope(s, 0, 2.0);
      a.set_prediction_slope(s, 1, 1.0);
      step(a, 8.0, 2);
      REQUIRE(a.last_stats().ga_runs == 1);
      for (int c : slots(a)) {
        if (c == s) continue;
        for (int k = 0; k < 2; ++k) CHECK(a.slope(c, k, 0) == a.slope(s, k, 0));
        if (recentre) {
          for (int k = 0; k < 2; ++k)
            CHECK(linear_action(a, c, k, probe) ==
                  doctest::Approx(linear_action(a, s, k, probe)).epsilon(1e-12));
          CHECK(linear_prediction(a, c, probe) ==
                doctest::Approx(linear_prediction(a, s, probe)).epsilon(1e-12));
        } else {
          // The parent's offsets at the child's centre: another function of x.
          CHECK(a.action(c, 0) == a.action(s, 0));
          CHECK(a.prediction_offset(c) == a.prediction_offset(s));
          if (std::fabs(linear_action(a, c, 0, probe) - linear_action(a, s, 0, probe)) > 1e-3)
            ++moved;
        }
      }
    }
  }
  CHECK(moved > 5);
}

TEST_CASE("crossover children take each action's slope with its gene and re-centre it") {
  const std::vector<double> probe = {0.7};
  int from_b = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Agent a(linear_ga_params(1.0, 0.0, true), unit_bounds(1), unit_bounds(2), seed);
    const int A = put(a, 0.1, 0.5, {0.50, 0.30}, 8.0, 0.0, 0.5, 10.0);
    const int B = put(a, 0.2, 0.9, {0.52, 0.32}, 8.0, 0.0, 0.5, 10.0);
    a.set_slope(A, 0, 0, 0.3);
    a.set_slope(A, 1, 0, -0.1);
    a.set_slope(B, 0, 0, -0.2);
    a.set_slope(B, 1, 0, 0.25);
    step(a, 8.0);
    for (int c : slots(a)) {
      if (c == A || c == B) continue;
      for (int k = 0; k < 2; ++k) {
        const int src = a.slope(c, k, 0) == a.slope(A, k, 0) ? A : B;
        REQUIRE(a.slope(c, k, 0) == a.slope(src, k, 0));
        if (src == B) ++from_b;
        CHECK(linear_action(a, c, k, probe) ==
              doctest::Approx(linear_action(a, src, k, probe)).epsilon(1e-12));
      }
      // The prediction: the mean of the parents' linear predictions, as a function of x.
      CHECK(linear_prediction(a, c, probe) ==
            doctest::Approx(0.5 * (linear_prediction(a, A, probe) + linear_prediction(a, B, probe)))
                .epsilon(1e-12));
    }
  }
  CHECK(from_b > 10);
}

// Children by mutation alone (every gene, by up to m of the range), each action kept.
Params near_params(double radius, double m) {
  Params p = ga_params();
  p.chi = 0.0;
  p.mu = 1.0;
  p.m = m;
  p.m_action = 0.0;
  p.absorb_radius = radius;
  return p;
}
// Children left in the population after one GA on a rule over [lo, hi] (n seeds).
int near_children(const Params& p, double lo, double hi, int seeds = 20) {
  int kids = 0;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    Agent a(p, unit_bounds(1), unit_bounds(1), seed);
    put(a, lo, hi, {0.5}, 10.0, 0.0, 0.5);
    const double x[1] = {0.5 * (lo + hi)};
    a.act(x, false, true);
    a.reward(10.0, true);
    kids += a.macro_size() - 1;
    CHECK(a.micro_size() == 3);
  }
  return kids;
}

TEST_CASE("a child within absorb_radius widths of a rule of the set is absorbed into it") {
  // [0.2, 0.6]: width 0.4, radius 0.05 = 0.02 of the range; the bounds move <= 0.01.
  CHECK(near_children(near_params(0.05, 0.01), 0.2, 0.6) == 0);
  CHECK(near_children(near_params(0.0, 0.01), 0.2, 0.6) == 40);  // XCS: only identical
  // Moves up to 0.3 of the range: a child is absorbed only when both bounds moved
  // <= 0.02 (probability ~0.004), so nearly every child stays.
  CHECK(near_children(near_params(0.05, 0.3), 0.2, 0.6) >= 38);
  // The radius is in widths of the rule's interval: [0.5, 0.52] tolerates 0.001, and
  // moves up to 0.01 leave both bounds within it with probability ~0.01.
  CHECK(near_children(near_params(0.05, 0.01), 0.5, 0.52) >= 38);
}

TEST_CASE("the nearest rule of the set absorbs a near child, never one of another action") {
  // B (first slot, fitness ~0: never a parent) is within the radius of A's children
  // (0.01 / 0.4 = 0.025 widths) but A is nearer (<= 0.0025).
  Params p = near_params(0.05, 0.001);
  Agent a(p, unit_bounds(1), unit_bounds(1), 3);
  const int B = put(a, 0.21, 0.61, {0.5}, 10.0, 0.0, 1e-12);
  const int A = put(a, 0.2, 0.6, {0.5}, 10.0, 0.0, 0.5);
  step(a, 10.0);
  CHECK(a.numerosity(A) == 3);
  CHECK(a.numerosity(B) == 1);
  CHECK(a.macro_size() == 2);
  // Discrete actions: a mutated child takes another level, so no rule of its parent's
  // set (all on one level) absorbs it, however near its condition.
  Params q = near_params(0.05, 0.001);
  q.action_levels = 3;
  CHECK(near_children(q, 0.2, 0.6) == 40);
  // Continuous actions beyond the cluster threshold (0.1): moves up to 0.5 leave a child
  // within it with probability 0.2.
  Params r = near_params(0.05, 0.001);
  r.m_action = 0.5;
  const int far = near_children(r, 0.2, 0.6);
  CHECK(far >= 24);  // 0.8 * 40 expected
  CHECK(far <= 38);
}

TEST_CASE("GA subsumption needs an accurate, experienced, more general parent") {
  auto children = [](double exp, double err) {
    int total = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      Params p = subsumption_params();
      Agent a(p, unit_bounds(3), unit_bounds(1), seed);
      const int s = put(a, 0.0, 1.0, {0.5}, 10.0, err, 0.5, exp);
      step(a, 10.0, 3);
      total += a.macro_size() - 1;
      if (a.macro_size() == 1) CHECK(a.numerosity(s) == 3);
    }
    return total;
  };
  CHECK(children(30.0, 0.0) == 0);  // every child subsumed (or identical)
  CHECK(children(5.0, 0.0) > 10);   // inexperienced: children stay
  CHECK(children(30.0, 3.0) > 10);  // inaccurate: children stay
}

TEST_CASE("GA subsumption reads the error threshold in the units of epsilon_units") {
  // Payoffs 0 and 40 credited first (to a rule elsewhere): in range units epsilon_0 = 0.1
  // is an error threshold of 4, so a parent erring ~2.5 is accurate and absorbs its
  // children; in payoff units (0.1) it is not.
  auto absorbed = [](EpsilonUnits units) {
    int total = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      Params p = subsumption_params();
      p.epsilon_units = units;
      p.epsilon_0 = 0.1;
      Agent a(p, unit_bounds(3), unit_bounds(1), seed);
      // Z over [0, 0.1] x [0, 1]^2, s over [0.2, 1] x [0, 1]^2 (so half its children
      // are more specific than it).
      const double zlo[3] = {0.0, 0.0, 0.0}, zhi[3] = {0.1, 1.0, 1.0};
      const double slo[3] = {0.2, 0.0, 0.0}, shi[3] = {1.0, 1.0, 1.0}, act[1] = {0.5};
      a.insert(zlo, zhi, act, 0.0, 0.0, 0.5, 30.0, 0.0, 1.0, 1);
      const int s = a.insert(slo, shi, act, 10.0, 3.0, 0.5, 30.0, 0.0, 1.0, 1);
      const double elsewhere[3] = {0.05, 0.5, 0.5};
      for (double r : {0.0, 40.0}) {
        a.act(elsewhere, false, true);
        a.reward(r, true);
      }
      CHECK(a.epsilon_threshold() == doctest::Approx(units == EpsilonUnits::Range ? 4.0 : 0.1));
      step(a, 10.0, 3);
      total += a.numerosity(s) - 1;
    }
    return total;
  };
  CHECK(absorbed(EpsilonUnits::Range) >= 5);  // 10 measured
  CHECK(absorbed(EpsilonUnits::Payoff) == 0);
}

TEST_CASE("multi-step GA subsumption looks for the subsumer in the credited set only") {
  // P over [0.1, 0.3] is credited (gamma > 0) during the act at 0.8, where the current
  // set is G over [0.35, 1] alone: accurate, experienced, the same action. P's mutated
  // children that G contains are not G's to absorb (G is not in P's set), and P is too
  // young to subsume them.
  int absorbed = 0, inside = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Params p = subsumption_params();
    p.gamma = 0.71;
    p.m = 0.5;
    Agent a(p, unit_bounds(1), unit_bounds(1), seed);
    const int P = put(a, 0.1, 0.3, {0.5}, 10.0, 0.0, 0.5, 0.0);
    const int G = put(a, 0.35, 1.0, {0.5}, 10.0, 0.0, 0.5, 30.0);
    const double x0[1] = {0.2}, x1[1] = {0.8};
    a.act(x0, false, true);
    a.reward(10.0, false);
    a.act(x1, false, true);  // credits P's set; the GA runs on it
    CHECK(a.last_stats().ga_runs == 1);
    absorbed += a.numerosity(G) - 1;
    for (int c : slots(a))
      if (c != P && c != G && a.lower(c, 0) >= 0.35 && a.upper(c, 0) <= 1.0) ++inside;
  }
  CHECK(inside >= 3);  // children G would have absorbed from the current set
  CHECK(absorbed == 0);
}

TEST_CASE("action-set subsumption absorbs only strictly more specific rules") {
  Params p = quiet_params();
  p.set_subsumption = true;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  const int G = put(a, 0.0, 1.0, {0.50}, 10.0, 0.0, 0.5, 30.0);
  const int T = put(a, 0.2, 0.4, {0.52}, 10.0, 5.0, 0.5, 0.0);
  const int E = put(a, 0.0, 1.0, {0.53}, 10.0, 5.0, 0.5, 0.0);
  step(a, 10.0);
  CHECK(a.numerosity(G) == 2);
  CHECK(!a.alive(T));
  CHECK(a.alive(E));  // as general as G: not subsumed
}
