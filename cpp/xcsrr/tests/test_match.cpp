// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "support.hpp"

using namespace xcsrr;
using test::put;
using test::quiet_params;
using test::unit_bounds;

TEST_CASE("closed intervals match, inputs are clipped to their bounds") {
  Agent a(quiet_params(), unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.0, 0.5, {0.2});
  put(a, 0.5, 1.0, {0.8});
  const double x1[1] = {0.2}, x2[1] = {0.5}, x3[1] = {7.0};
  a.act(x1, false, false);
  CHECK(a.last_stats().match_size == 1);
  a.act(x2, false, false);
  CHECK(a.last_stats().match_size == 2);
  const double* out = a.act(x3, false, false);  // clipped to 1.0
  CHECK(a.last_stats().match_size == 1);
  CHECK(out[0] == 0.8);
}

TEST_CASE("a test step without a match uses the nearest rules") {
  Agent a(quiet_params(), unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.0, 0.1, {0.2});
  put(a, 0.6, 0.7, {0.9});
  const double x[1] = {0.45};
  const double* out = a.act(x, false, false);
  CHECK(a.last_stats().fallback);
  CHECK(out[0] == 0.9);  // 0.15 from [0.6, 0.7], 0.35 from [0, 0.1]
}

TEST_CASE("covering fills [M] up to theta_mna, at most max_cover rules per step") {
  Params p = quiet_params();
  p.theta_mna = 3;
  Agent a(p, unit_bounds(2), unit_bounds(1), 3);
  const double x[2] = {0.3, 0.9};
  a.act(x, true, true);
  CHECK(a.last_stats().covered == 3);
  CHECK(a.last_stats().match_size == 3);
  for (int s = 0; s < a.capacity(); ++s) {
    if (!a.alive(s)) continue;
    for (int i = 0; i < 2; ++i) {
      CHECK(a.lower(s, i) <= x[i]);
      CHECK(x[i] <= a.upper(s, i));
      CHECK(a.lower(s, i) >= 0.0);
      CHECK(a.upper(s, i) <= 1.0);
    }
    CHECK(a.prediction(s) == p.p_init);
    CHECK(a.fitness(s) == p.f_init);
  }
  a.reward(1.0, true);
  p.theta_mna = 50;
  p.max_cover = 4;
  Agent b(p, unit_bounds(2), unit_bounds(1), 3);
  b.act(x, true, true);
  CHECK(b.last_stats().covered == 4);
}

TEST_CASE("covering by volume spans about r0 of the input space") {
  // Per input r0^(1/d): with r0 = 0.04 in 2-D each half-width is below 0.2 of the range.
  Params p = quiet_params();
  p.cover_spread = CoverSpread::Volume;
  p.r0 = 0.04;
  p.theta_mna = 20;
  p.max_cover = 20;
  Agent a(p, unit_bounds(2), unit_bounds(1), 4);
  const double x[2] = {0.5, 0.5};
  a.act(x, true, true);
  double widest = 0.0;
  for (int s = 0; s < a.capacity(); ++s)
    if (a.alive(s)) widest = std::max(widest, a.upper(s, 0) - a.lower(s, 0));
  CHECK(widest <= 0.4);
  CHECK(widest > 0.2);  // per input it would be at most 0.08
}

// The volumes of a's live rules over d unit inputs, each rule checked to hold x inside
// the bounds.
static std::vector<double> covered_volumes(const Agent& a, const double* x, int d) {
  std::vector<double> out;
  for (int s = 0; s < a.capacity(); ++s) {
    if (!a.alive(s)) continue;
    double v = 1.0;
    for (int i = 0; i < d; ++i) {
      CHECK(a.lower(s, i) <= x[i]);
      CHECK(a.upper(s, i) >= x[i]);
      CHECK(a.lower(s, i) >= 0.0);
      CHECK(a.upper(s, i) <= 1.0);
      v *= a.upper(s, i) - a.lower(s, i);
    }
    out.push_back(v);
  }
  return out;
}

TEST_CASE("covering shifted spans r0 of the input space on average, inside the bounds") {
  // 11 inputs: the mean volume of 400 covering rules (around 4 inputs) near r0; by volume
  // (clipped sides) it is about 0.005.
  Params p = quiet_params();
  p.cover_spread = CoverSpread::Shifted;
  p.r0 = 0.2;
  p.N = 500;
  p.theta_mna = 100;
  p.max_cover = 100;
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 4; ++k) {
    Agent a(p, unit_bounds(11), unit_bounds(1), 10 + k);
    double x[11];
    for (int i = 0; i < 11; ++i) x[i] = (i * 7 + k * 3) % 10 / 9.0;
    a.act(x, true, true);
    for (double v : covered_volumes(a, x, 11)) {
      sum += v;
      ++n;
    }
  }
  CHECK(n == 400);
  CHECK(sum / n > 0.15);
  CHECK(sum / n < 0.27);
}

TEST_CASE("covering by shares spans exactly r0 of the input space, shifted inside") {
  // 11 inputs, x at a corner: each rule's widths multiply to r0 and hold x in the bounds.
  Params p = quiet_params();
  p.cover_spread = CoverSpread::Shares;
  p.r0 = 0.1;
  p.p_hash = 0.2;
  p.theta_mna = 30;
  p.max_cover = 30;
  Agent a(p, unit_bounds(11), unit_bounds(1), 4);
  double x[11];
  for (int i = 0; i < 11; ++i) x[i] = i % 2 ? 1.0 : 0.02;
  a.act(x, true, true);
  const std::vector<double> vols = covered_volumes(a, x, 11);
  for (double v : vols) CHECK(v == doctest::Approx(0.1).epsilon(1e-9));
  CHECK(vols.size() == 30);
}

TEST_CASE("covering shifted or by shares holds x in floating point, center-spread too") {
  // Bounds away from 0 with x at the lower bound: the centre-spread interval's a - b can
  // round above x (a - |x - a| is not x when a and x are far apart), and x then matched
  // none of the rules covered for it.
  for (auto spread : {CoverSpread::Shifted, CoverSpread::Shares}) {
    for (auto cond : {Condition::CenterSpread, Condition::LowerUpper, Condition::Unordered}) {
      Params p = quiet_params();
      p.cover_spread = spread;
      p.condition = cond;
      p.N = 500;
      p.theta_mna = 200;
      p.max_cover = 200;
      Eigen::MatrixX2d b(3, 2);
      b << 0.1, 13.1, 0.001, 0.701, 100.0, 1000100.0;
      Agent a(p, b, unit_bounds(1), 7);
      const double x[3] = {0.1, 0.001, 100.0};
      a.act(x, true, true);
      int n = 0;
      for (int s = 0; s < a.capacity(); ++s) {
        if (!a.alive(s)) continue;
        for (int i = 0; i < 3; ++i) {
          CHECK(a.lower(s, i) <= x[i]);
          CHECK(a.upper(s, i) >= x[i]);
        }
        ++n;
      }
      CHECK(n == 200);
      CHECK(a.last_stats().match_size == 200);
    }
  }
}

TEST_CASE("covering shifted keeps a tiny r0 in one input") {
  // One input: the side r is r0 itself (the mean width r E[S] = r while r S stays below
  // 1); a bisection on [0, 1e6] resolves only 1e6 / 2^100 (8e-25) and gave r0 1e-30 a
  // side of 4e-25. x near 0 so that widths of 1e-30 are representable.
  Params p = quiet_params();
  p.cover_spread = CoverSpread::Shifted;
  p.r0 = 1e-30;
  p.theta_mna = 100;
  p.max_cover = 100;
  Agent a(p, unit_bounds(1), unit_bounds(1), 3);
  const double x[1] = {1e-20};
  a.act(x, true, true);
  double sum = 0.0;
  int n = 0;
  for (int s = 0; s < a.capacity(); ++s) {
    if (!a.alive(s)) continue;
    sum += a.upper(s, 0) - a.lower(s, 0);
    ++n;
  }
  CHECK(n == 100);
  CHECK(sum / n > 0.7e-30);  // the mean width r0 (sides U(0, r0))
  CHECK(sum / n < 1.3e-30);
}
