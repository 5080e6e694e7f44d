// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "support.hpp"

using namespace xcsrr;
using test::put;
using test::quiet_params;
using test::unit_bounds;

TEST_CASE("matched actions form clusters; exploitation takes the best prediction (Eq. 1)") {
  Agent a(quiet_params(), unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.0, 1.0, {0.1}, 10.0);
  put(a, 0.0, 1.0, {0.9}, 5.0);
  const double x[1] = {0.4};
  const double* out = a.act(x, false, false);
  CHECK(a.last_stats().clusters == 2);
  CHECK(out[0] == 0.1);
  // Eq. 1 weighs predictions by fitness: 20 at fitness 0.01 does not beat 10 at 0.5.
  put(a, 0.0, 1.0, {0.95}, 20.0, 0.0, 0.01);
  put(a, 0.0, 1.0, {0.85}, 5.0, 0.0, 0.01);
  out = a.act(x, false, false);
  // cluster {0.85, 0.9, 0.95}: (5 * 0.5 + 20 * 0.01 + 5 * 0.01) / 0.52 = 5.288 < 10
  CHECK(out[0] == 0.1);
}

TEST_CASE("the applied action is the cluster's weighted mean (Eq. 2)") {
  Params p = quiet_params();
  Agent byfit(p, unit_bounds(1), unit_bounds(1), 1);
  put(byfit, 0.0, 1.0, {0.10}, 10.0, 0.0, 0.2, 0.0, 1.0, 1);
  put(byfit, 0.0, 1.0, {0.14}, 10.0, 0.0, 0.6, 0.0, 1.0, 3);
  const double x[1] = {0.5};
  CHECK(byfit.act(x, false, false)[0] == doctest::Approx((0.10 * 0.2 + 0.14 * 0.6) / 0.8));
  p.action_weight = ActionWeight::Numerosity;
  Agent bynum(p, unit_bounds(1), unit_bounds(1), 1);
  put(bynum, 0.0, 1.0, {0.10}, 10.0, 0.0, 0.2, 0.0, 1.0, 1);
  put(bynum, 0.0, 1.0, {0.14}, 10.0, 0.0, 0.6, 0.0, 1.0, 3);
  CHECK(bynum.act(x, false, false)[0] == doctest::Approx((0.10 + 3 * 0.14) / 4));
  CHECK(bynum.last_stats().clusters == 1);
  CHECK(bynum.last_stats().action_set_size == 2);
}

TEST_CASE("discrete actions: one action set per distinct level") {
  Params p = quiet_params();
  p.action_levels = 3;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.0, 1.0, {0.5});
  put(a, 0.0, 1.0, {0.5});
  put(a, 0.0, 1.0, {1.0});
  const double x[1] = {0.5};
  a.act(x, false, false);
  CHECK(a.last_stats().clusters == 2);
  CHECK(a.last_stats().threshold == 0.0);
}

TEST_CASE("exploration noise moves explore steps only") {
  Params p = quiet_params();
  p.action_noise = 0.05;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.0, 1.0, {0.5});
  const double x[1] = {0.5};
  CHECK(a.act(x, false, false)[0] == 0.5);
  double moved = 0.0;
  for (int t = 0; t < 20; ++t) moved += std::fabs(a.act(x, true, false)[0] - 0.5);
  CHECK(moved > 0.0);
  CHECK(moved / 20 < 0.2);
}

TEST_CASE("support_margin: within the margin the best-supported cluster wins") {
  Params p = quiet_params();  // epsilon_0 = 0.2 in payoff units
  auto pick = [&](double margin) {
    p.support_margin = margin;
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    put(a, 0.0, 1.0, {0.1}, 10.0, 0.0, 0.01);  // a lone new rule, the higher prediction
    put(a, 0.0, 1.0, {0.9}, 9.9, 0.0, 0.5);    // an established one, 0.1 below it
    const double x[1] = {0.5};
    return a.act(x, false, false)[0];
  };
  CHECK(pick(0.0) == 0.1);   // XCS: the highest prediction
  CHECK(pick(0.25) == 0.1);  // 0.05 of payoff: the gap of 0.1 is beyond it
  CHECK(pick(1.0) == 0.9);   // 0.2 of payoff: not told apart, fitness sum 0.5 > 0.01
}

TEST_CASE("clip_prediction: the prediction array reads predictions within the payoff range") {
  // Two rules over [0.2, 1] with linear predictions (offset, slope) and actions 0.1 and
  // 0.9, after payoffs 1 and 0 credited elsewhere; the action exploited at x = 0.9.
  auto pick = [&](bool clip, double q1, double v1, double q9, double v9, bool nine_first) {
    Params p = quiet_params();
    p.prediction_model = PredictionModel::Linear;
    p.clip_prediction = clip;
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    put(a, 0.0, 0.05, {0.5}, 0.5);  // takes the credits below
    auto rule = [&](double act, double q, double v) {
      a.set_prediction_slope(put(a, 0.2, 1.0, {act}, q, 0.0, 0.5), 0, v);
    };
    if (nine_first) rule(0.9, q9, v9);
    rule(0.1, q1, v1);
    if (!nine_first) rule(0.9, q9, v9);
    const double x0[1] = {0.01};
    for (double r : {1.0, 0.0}) {  // payoffs credited so far: [0, 1]
      a.act(x0, true, true);
      a.reward(r, true);
    }
    const double x[1] = {0.9};
    return a.act(x, false, false)[0];
  };
  // Above: 1.0 flat against 0.8 + 2 (0.9 - 0.6) = 1.4; clipped, both read 1.0 and the tie
  // goes to the first cluster (0.1's).
  CHECK(pick(false, 1.0, 0.0, 0.8, 2.0, false) == 0.9);
  CHECK(pick(true, 1.0, 0.0, 0.8, 2.0, false) == 0.1);
  // Below: -0.1 against -0.6; clipped, both read 0 and the tie goes to 0.9's, first now.
  CHECK(pick(false, -0.1, 0.0, -0.6, 0.0, true) == 0.1);
  CHECK(pick(true, -0.1, 0.0, -0.6, 0.0, true) == 0.9);
}

TEST_CASE("clip_test: test decisions read predictions within the payoff range, learning ones not") {
  // clip_prediction's setting above (0.1's rule flat at 1.0, 0.9's at 0.8 + 2 (0.9 - 0.6) =
  // 1.4 at x = 0.9) with clip_prediction off: a test decision clips (the tie goes to 0.1's,
  // the first cluster), a learning greedy decision at the same state does not.
  auto pick = [&](bool clip_test, bool learn) {
    Params p = quiet_params();
    p.prediction_model = PredictionModel::Linear;
    p.clip_test = clip_test;
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    put(a, 0.0, 0.05, {0.5}, 0.5);
    a.set_prediction_slope(put(a, 0.2, 1.0, {0.1}, 1.0, 0.0, 0.5), 0, 0.0);
    a.set_prediction_slope(put(a, 0.2, 1.0, {0.9}, 0.8, 0.0, 0.5), 0, 2.0);
    const double x0[1] = {0.01};
    for (double r : {1.0, 0.0}) {
      a.act(x0, true, true);
      a.reward(r, true);
    }
    const double x[1] = {0.9};
    return a.act(x, false, learn)[0];
  };
  CHECK(pick(false, false) == 0.9);
  CHECK(pick(true, false) == 0.1);
  CHECK(pick(true, true) == 0.9);
  CHECK(pick(false, true) == 0.9);
}

TEST_CASE("pessimism: the prediction array reads each prediction minus a multiple of its error") {
  auto pick = [&](double k) {
    Params p = quiet_params();
    p.pessimism = k;
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    put(a, 0.0, 1.0, {0.1}, 10.0, 1.2, 0.5);  // high and inaccurate
    put(a, 0.0, 1.0, {0.9}, 9.8, 0.1, 0.5);   // a little lower, accurate
    const double x[1] = {0.5};
    return a.act(x, false, false)[0];
  };
  CHECK(pick(0.0) == 0.1);  // XCS: 10 > 9.8
  CHECK(pick(0.1) == 0.1);  // 10 - 0.12 = 9.88 > 9.8 - 0.01 = 9.79
  CHECK(pick(1.0) == 0.9);  // 10 - 1.2 = 8.8 < 9.8 - 0.1 = 9.7
}

TEST_CASE("support_prior: a cluster's value shrinks toward the lowest payoff by its fitness") {
  // A lone rule of fitness 0.01 predicting 12 against two rules of fitness 0.5 predicting
  // 9.6 (payoffs 0 and 10 credited elsewhere first: the prior is 0). With support_prior
  // s the value of a cluster of fitness sum F and prediction p is F p / (F + s 1.01):
  // s = 0.01: 0.12 / 0.0201 = 5.97 against 9.6 / 1.0101 = 9.50, the established one;
  // s = 0.0001: 0.12 / 0.010101 = 11.88 against 9.599: the lone rule still.
  auto pick = [&](double s) {
    Params p = quiet_params();
    p.support_prior = s;
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    put(a, 0.0, 0.05, {0.5}, 5.0);  // takes the credits below
    put(a, 0.2, 1.0, {0.1}, 12.0, 0.0, 0.01);
    put(a, 0.2, 1.0, {0.9}, 9.6, 0.0, 0.5);
    put(a, 0.2, 1.0, {0.9}, 9.6, 0.0, 0.5);
    const double x0[1] = {0.01};
    for (double r : {10.0, 0.0}) {
      a.act(x0, true, true);
      a.reward(r, true);
    }
    const double x[1] = {0.6};
    return a.act(x, false, false)[0];
  };
  CHECK(pick(0.0) == 0.1);  // XCS: the highest prediction
  CHECK(pick(0.0001) == 0.1);
  CHECK(pick(0.01) == 0.9);
  // Before any payoff is credited there is no prior: the values are XCS's.
  Params p = quiet_params();
  p.support_prior = 0.01;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.2, 1.0, {0.1}, 12.0, 0.0, 0.01);
  put(a, 0.2, 1.0, {0.9}, 9.6, 0.0, 0.5);
  const double x[1] = {0.6};
  CHECK(a.act(x, false, false)[0] == 0.1);
}

TEST_CASE("explore_thin: the random explore steps draw the clusters of little fitness") {
  // Two clusters at x, fitness sums 0.9 (action 0.1) and 0.1 (action 0.9), every explore
  // step random (epsilon 1). Uniform: each half the steps. With q = 1 the weights are
  // 1 / 0.91 and 1 / 0.11: the thin cluster 0.892 of the steps; q = 2: 0.986.
  auto share = [&](double q) {
    Params p = quiet_params();
    p.exploration = Exploration::Epsilon;
    p.epsilon = 1.0;
    p.explore_thin = q;
    Agent a(p, unit_bounds(1), unit_bounds(1), 7);
    put(a, 0.0, 1.0, {0.1}, 5.0, 0.0, 0.9);
    put(a, 0.0, 1.0, {0.9}, 5.0, 0.0, 0.1);
    const double x[1] = {0.5};
    int thin = 0;
    for (int t = 0; t < 4000; ++t) thin += a.act(x, true, false)[0] > 0.5;
    return thin / 4000.0;
  };
  CHECK(share(0.0) == doctest::Approx(0.5).epsilon(0.05));
  CHECK(share(1.0) == doctest::Approx(0.892).epsilon(0.03));
  CHECK(share(2.0) == doctest::Approx(0.986).epsilon(0.01));
}

TEST_CASE("test_support_prior: the prior at test decisions only") {
  // The setting of the test above, the established rules' fitness discounted at test by
  // test_experience 400 at experience 399 (weight 1) and the lone rule's at experience 0
  // (0.0025: 0.000025). With test_support_prior 0.01 a test decision (learn = false) reads
  // 0.0003 / 0.010125 = 0.03 for the lone rule against 9.6 / 1.01 = 9.50 and takes the
  // established cluster; a learning decision (learn = true, no prior) takes the lone
  // rule's 12, and so does a test decision with the option off.
  auto pick = [&](double s, bool learn) {
    Params p = quiet_params();
    p.test_support_prior = s;
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    put(a, 0.0, 0.05, {0.5}, 5.0);  // takes the credits below
    put(a, 0.2, 1.0, {0.1}, 12.0, 0.0, 0.01);
    put(a, 0.2, 1.0, {0.9}, 9.6, 0.0, 0.5, 399.0);
    put(a, 0.2, 1.0, {0.9}, 9.6, 0.0, 0.5, 399.0);
    const double x0[1] = {0.01};
    for (double r : {10.0, 0.0}) {
      a.act(x0, true, true);
      a.reward(r, true);
    }
    const double x[1] = {0.6};
    return a.act(x, false, learn)[0];
  };
  CHECK(pick(0.0, false) == 0.1);
  CHECK(pick(0.01, false) == 0.9);
  CHECK(pick(0.01, true) == 0.1);
  CHECK(pick(1e-6, false) == 0.1);  // 0.0003 / 0.000026 = 11.5 > 9.6
}
