// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <limits>
#include <stdexcept>

#include "xcsrr/params.hpp"

using namespace xcsrr;

TEST_CASE("the table gives Table 1's values and typed choices") {
  const Params p;
  CHECK(p.N == 7000);
  CHECK(p.beta == 0.15);
  CHECK(p.nu == 5.0);
  CHECK(p.gamma == 0.95);  // XCS's usual value; Table 1 (table1_params()): 0.71
  CHECK(p.theta_mna == 25);
  CHECK(p.linkage == Linkage::Median);
  CHECK(p.condition == Condition::LowerUpper);
  CHECK(p.cover_spread == CoverSpread::Shifted);
  CHECK(p.r0 == 0.1);
  CHECK(p.cover_shape == 0.1);
  CHECK(p.action_update == ActionUpdate::Cacla);
  CHECK(p.prediction_model == PredictionModel::Linear);
  CHECK(p.action_model == ActionModel::Linear);
  CHECK(p.cluster_by == ClusterBy::Offset);
  CHECK(p.selection == Selection::Tournament);
  CHECK(p.epsilon_units == EpsilonUnits::Range);
  CHECK(p.epsilon_0 == 0.02);
  CHECK(p.best_action_deletion == 4.0);
  CHECK(p.absorb_radius == 0.05);
  CHECK(p.exploration == Exploration::Epsilon);
  CHECK(p.epsilon == 0.4);
  CHECK(p.support_margin == 0.0);
  CHECK(p.noise_share == 1.0);
  CHECK(p.pessimism == 1.0);
  CHECK(!p.clip_prediction);
  CHECK(p.clip_test);
  CHECK(p.support_prior == 0.0);
  CHECK(p.test_support_prior == 0.003);
  CHECK(p.support_target == SupportTarget::Mean);
  CHECK(p.noise_steps == NoiseSteps::All);  // an option
  CHECK(p.epsilon_niche == 2.0);
  CHECK(p.epsilon_niche_floor == 0.1);
  CHECK(p.action_credit == ActionCredit::Local);
  CHECK(p.epsilon_niche_trust == 0.2);
  CHECK(p.m_decades == 0.0);
  CHECK(p.m_adapt == 0.5);
  CHECK(p.m_adapt_min == 0.001);
  CHECK(p.m_adapt_absorb);
  CHECK(p.local_first);
  CHECK(p.mate_trust == 0.1);
  CHECK(p.mate_binary);
  CHECK(!p.epsilon_niche_bootstrap);
}

TEST_CASE("specs follow the table's order and name every choice") {
  const auto& s = param_specs();
  REQUIRE(s.size() == 89);
  CHECK(std::string(s.front().name) == "N");
  CHECK(std::string(s.back().name) == "rls_delta");
  for (const auto& spec : s) {
    CHECK(spec.doc[0] != '\0');
    CHECK((spec.kind == ParamKind::Choice) == !spec.choices.empty());
    // Every number has a range; bools and choices have none.
    const bool number = spec.kind == ParamKind::Int || spec.kind == ParamKind::Real;
    CHECK((spec.range.kind != Range::Kind::Any) == number);
  }
  CHECK(choice_index("linkage", "single") == 2);
  CHECK(choice_index("deletion", "paper") == 1);
  CHECK_THROWS_AS(choice_index("linkage", "ward"), std::invalid_argument);
  CHECK_THROWS_AS(choice_index("beta", "x"), std::invalid_argument);
  CHECK(split_choices(" a  bc d ") == std::vector<std::string>{"a", "bc", "d"});
}

TEST_CASE("get and set by name round-trip and reject what the field cannot hold") {
  Params p;
  set_param(p, "linkage", 3);
  CHECK(p.linkage == Linkage::Complete);
  CHECK(get_param(p, "linkage") == 3.0);
  set_param(p, "ga_subsumption", 1);
  CHECK(p.ga_subsumption);
  set_param(p, "N", 42);
  CHECK(get_param(p, "N") == 42.0);
  CHECK_THROWS_AS(set_param(p, "linkage", 5), std::invalid_argument);
  CHECK_THROWS_AS(set_param(p, "linkage", 1.5), std::invalid_argument);
  CHECK_THROWS_AS(set_param(p, "N", 2.5), std::invalid_argument);
  CHECK_THROWS_AS(set_param(p, "beta", 1.0 / 0.0), std::invalid_argument);
  CHECK_THROWS_AS(set_param(p, "nope", 1), std::invalid_argument);
  CHECK_THROWS_AS(set_param(p, "ga_subsumption", 0.5), std::invalid_argument);
  CHECK_THROWS_AS(set_param(p, "ga_subsumption", 2), std::invalid_argument);
  CHECK_THROWS_AS(get_param(p, "nope"), std::invalid_argument);
  CHECK(p.linkage == Linkage::Complete);  // unchanged by the rejected calls
}

TEST_CASE("validate names the first bad parameter") {
  Params p;
  p.validate();
  p.beta = 0.0;
  try {
    p.validate();
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("beta") != std::string::npos);
  }
  Params q;
  q.action_levels = 1;
  CHECK_THROWS_AS(q.validate(), std::invalid_argument);
  // Two bad parameters: the first in the table's order is named.
  Params r;
  r.eta = 2.0;
  r.tau = 0.0;
  CHECK_THROWS_WITH(r.validate(), "parameter tau must be in (0, 1], got 0");
}

TEST_CASE("each kind of range accepts its bounds and rejects beyond them") {
  auto msg = [](auto set) {
    Params p;
    set(p);
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("ok");
  };
  CHECK(msg([](Params& p) { p.beta = 1.0; }) == "ok");
  CHECK(msg([](Params& p) { p.gamma = 0.0; }) == "ok");
  CHECK(msg([](Params& p) { p.gamma = 1.0; }) == "ok");
  CHECK(msg([](Params& p) { p.action_levels = 2; }) == "ok");
  CHECK(msg([](Params& p) {
          p.credit_window = kMaxCreditWindow;
          p.gamma = 0.0;
        }) == "ok");
  CHECK(msg([](Params& p) { p.p_init = -1e100; }) == "ok");
  CHECK(msg([](Params& p) { p.theta_ga = 0.0; }) == "ok");
  CHECK(msg([](Params& p) { p.rls_delta = 1e12; }) == "ok");
  CHECK(msg([](Params& p) { p.gamma = 1.5; }) == "parameter gamma must be in [0, 1], got 1.5");
  CHECK(msg([](Params& p) { p.rls_delta = 1e-7; }) ==
        "parameter rls_delta must be in [1e-6, 1e12], got 1e-07");
  CHECK(msg([](Params& p) { p.nu = 0.0; }) == "parameter nu must be positive and finite, got 0");
  CHECK(msg([](Params& p) { p.theta_sub = -1.0; }) ==
        "parameter theta_sub must be non-negative and finite, got -1");
  // Values far from 1 keep their digits: neither 0.000000 nor 301 of them.
  CHECK(msg([](Params& p) { p.theta_sub = -1e-300; }) ==
        "parameter theta_sub must be non-negative and finite, got -1e-300");
  CHECK(msg([](Params& p) { p.gamma = 1e300; }) == "parameter gamma must be in [0, 1], got 1e+300");
  CHECK(msg([](Params& p) {
          p.credit_window = 65;
          p.gamma = 0.0;
        }) == "parameter credit_window must be in [1, 64], got 65");
  CHECK(msg([](Params& p) { p.action_levels = 1; }) ==
        "parameter action_levels must be 0 or in [2, 1000000], got 1");
  CHECK(msg([](Params& p) { p.action_levels = -1; }) ==
        "parameter action_levels must be 0 or in [2, 1000000], got -1");
  CHECK(msg([](Params& p) { p.p_init = 2e100; }) ==
        "parameter p_init must be finite with |p_init| <= 1e100");
  // NaN and infinity fail every kind of range (each written so that a NaN compares false).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {nan, inf, -inf}) {
    CHECK(msg([v](Params& p) { p.beta = v; }).rfind("parameter beta must be in (", 0) == 0);
    CHECK(msg([v](Params& p) { p.gamma = v; }).rfind("parameter gamma must be in [", 0) == 0);
    CHECK(msg([v](Params& p) { p.nu = v; }).rfind("parameter nu must be positive", 0) == 0);
    CHECK(msg([v](Params& p) { p.theta_sub = v; }).rfind("parameter theta_sub must be non", 0) ==
          0);
    CHECK(msg([v](Params& p) { p.p_init = v; }).rfind("parameter p_init must be finite", 0) == 0);
    CHECK(msg([v](Params& p) { p.rls_delta = v; }).rfind("parameter rls_delta must be in", 0) == 0);
  }
  CHECK(msg([](Params& p) { p.beta = 1.5; }) == "parameter beta must be in (0, 1], got 1.5");
  // What two parameters decide together.
  CHECK(msg([](Params& p) { p.credit_window = 2; }) == "ok");  // n-step Q credit (gamma > 0)
  CHECK(msg([](Params& p) { p.epsilon_0 = 1.5; }) ==
        "parameter epsilon_0 with epsilon_units = range is a fraction of the payoff range, in (0, "
        "1]");
  CHECK(msg([](Params& p) {
          p.epsilon_0 = 1.5;
          p.epsilon_units = EpsilonUnits::Payoff;
        }) == "ok");
}
