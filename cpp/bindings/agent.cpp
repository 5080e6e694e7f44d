// SPDX-License-Identifier: MIT
#include <nanobind/eigen/dense.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/string.h>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

#include "agent_lock.hpp"
#include "bindings.hpp"
#include "interrupt.hpp"
#include "ndarray.hpp"
#include "params_convert.hpp"

namespace nb = nanobind;

namespace xcsrr::bindings {

namespace {

using Vec = In<double, nb::ndim<1>>;
using Mat = In<double, nb::ndim<2>>;

// The population's columns, read with the agent locked (C++ only), then handed to NumPy.
nb::dict population(const BoundAgent& a) {
  std::size_t n = 0, d = 0, na = 0;
  std::vector<double> lower, upper, g1, g2, action, slope, pslope, poff, pred, err, fit, exp, ts,
      best, mstep, as;
  std::vector<std::int64_t> num, slot;
  locked(a, [&] {
    n = a.macro_size(), d = a.n_inputs(), na = a.n_actions();
    for (auto* v : {&lower, &upper, &g1, &g2, &pslope}) v->resize(n * d);
    action.resize(n * na);
    slope.resize(n * na * d);
    for (auto* v : {&pred, &poff, &err, &fit, &exp, &ts, &as, &best, &mstep}) v->resize(n);
    num.resize(n);
    slot.resize(n);
    std::size_t r = 0;
    for (int s = 0; s < a.capacity(); ++s) {
      if (!a.alive(s)) continue;
      for (std::size_t i = 0; i < d; ++i) {
        lower[r * d + i] = a.lower(s, i);
        upper[r * d + i] = a.upper(s, i);
        g1[r * d + i] = a.g1(s, i);
        g2[r * d + i] = a.g2(s, i);
        pslope[r * d + i] = a.prediction_slope(s, i);
      }
      for (std::size_t k = 0; k < na; ++k) {
        action[r * na + k] = a.action(s, k);
        for (std::size_t i = 0; i < d; ++i) slope[(r * na + k) * d + i] = a.slope(s, k, i);
      }
      pred[r] = a.prediction(s);
      poff[r] = a.prediction_offset(s);
      best[r] = a.best_action(s);
      mstep[r] = a.mutation_step(s);
      err[r] = a.error(s);
      fit[r] = a.fitness(s);
      exp[r] = a.experience(s);
      ts[r] = a.time_stamp(s);
      as[r] = a.set_size(s);
      num[r] = a.numerosity(s);
      slot[r] = s;
      ++r;
    }
  });
  nb::dict out;
  out["lower"] = to_numpy(std::move(lower), {n, d});
  out["upper"] = to_numpy(std::move(upper), {n, d});
  out["gene1"] = to_numpy(std::move(g1), {n, d});
  out["gene2"] = to_numpy(std::move(g2), {n, d});
  out["action"] = to_numpy(std::move(action), {n, na});
  out["slope"] = to_numpy(std::move(slope), {n, na, d});
  out["prediction"] = to_numpy(std::move(pred), {n});
  out["prediction_offset"] = to_numpy(std::move(poff), {n});
  out["prediction_slope"] = to_numpy(std::move(pslope), {n, d});
  out["error"] = to_numpy(std::move(err), {n});
  out["fitness"] = to_numpy(std::move(fit), {n});
  out["experience"] = to_numpy(std::move(exp), {n});
  out["time_stamp"] = to_numpy(std::move(ts), {n});
  out["set_size"] = to_numpy(std::move(as), {n});
  out["best_action"] = to_numpy(std::move(best), {n});
  out["mutation_step"] = to_numpy(std::move(mstep), {n});
  out["numerosity"] = to_numpy(std::move(num), {n});
  out["slot"] = to_numpy(std::move(slot), {n});
  return out;
}

using AgentClass = nb::class_<BoundAgent>;

// The constructor and what is fixed at construction or read as one value.
void def_construction(AgentClass& c) {
  c.def(
       "__init__",
       [](BoundAgent* self, const std::map<std::string, double>& params,
          const Eigen::MatrixX2d& input_bounds, const Eigen::MatrixX2d& action_bounds,
          std::uint64_t seed) {
         new (self) BoundAgent(params_from_map(params), input_bounds, action_bounds, seed);
       },
       nb::arg("params"), nb::arg("input_bounds"), nb::arg("action_bounds"), nb::arg("seed"))
      .def_prop_ro("n_inputs", [](const BoundAgent& a) { return a.n_inputs(); })
      .def_prop_ro("n_actions", [](const BoundAgent& a) { return a.n_actions(); })
      .def_prop_ro("time", [](const BoundAgent& a) { return locked(a, [&] { return a.time(); }); })
      .def_prop_ro("seed", [](const BoundAgent& a) { return a.seed(); })
      .def_prop_ro("macro_size",
                   [](const BoundAgent& a) { return locked(a, [&] { return a.macro_size(); }); })
      .def_prop_ro(
          "epsilon_threshold",
          [](const BoundAgent& a) { return locked(a, [&] { return a.epsilon_threshold(); }); })
      .def_prop_ro("micro_size",
                   [](const BoundAgent& a) { return locked(a, [&] { return a.micro_size(); }); })
      .def_prop_ro("input_bounds",
                   [](const BoundAgent& a) -> const Eigen::MatrixX2d& { return a.input_bounds(); })
      .def_prop_ro("action_bounds",
                   [](const BoundAgent& a) -> const Eigen::MatrixX2d& { return a.action_bounds(); })
      .def("params", [](const BoundAgent& a) { return params_to_map(a.params()); });
}

// One learning or test step: act, then its reward.
void def_stepping(AgentClass& c) {
  c.def(
       "act",
       [](BoundAgent& a, Vec x, bool explore, bool learn) {
         const std::size_t n = x.shape(0);
         if (n != static_cast<std::size_t>(a.n_inputs()))
           throw nb::value_error(("x must have shape (" + std::to_string(a.n_inputs()) +
                                  ",), got (" + std::to_string(n) + ",)")
                                     .c_str());
         for (std::size_t i = 0; i < n; ++i)
           need(std::isfinite(x.data()[i]), "x must be finite (got NaN or inf)");
         auto out = owned<double>({static_cast<std::size_t>(a.n_actions())});
         locked(a, [&] {
           const double* r = a.act(x.data(), explore, learn);
           std::memcpy(out.data(), r, sizeof(double) * a.n_actions());
         });
         return out;
       },
       nb::arg("x"), nb::arg("explore"), nb::arg("learn"))
      .def(
          "reward",
          [](BoundAgent& a, double r, bool done) { locked(a, [&] { a.reward(r, done); }); },
          nb::arg("r"), nb::arg("done"));
}

// Counterfactual credit: every matched cluster's action and probe, credited later.
void def_counterfactual(AgentClass& c) {
  c.def(
       "counterfactual_act",
       [](BoundAgent& a, Vec x, int keep, bool actions) {
         need(x.shape(0) == static_cast<std::size_t>(a.n_inputs()), "x has the wrong length");
         const std::size_t na = static_cast<std::size_t>(a.n_actions());
         return locked(a, [&] {
           const std::size_t K =
               static_cast<std::size_t>(a.counterfactual_act(x.data(), keep, actions));
           auto acts = owned<double>({K, na});
           auto probes = owned<double>({K, na});
           if (K > 0) {
             const int last = a.counterfactual_waiting() - 1;
             std::memcpy(acts.data(), a.waiting_actions(last), sizeof(double) * K * na);
             std::memcpy(probes.data(), a.waiting_probes(last), sizeof(double) * K * na);
           }
           return nb::make_tuple(acts, probes);
         });
       },
       nb::arg("x"), nb::arg("keep") = 1, nb::arg("actions") = true)
      .def("last_action",
           [](BoundAgent& a) {
             auto out = owned<double>({static_cast<std::size_t>(a.n_actions())});
             locked(a,
                    [&] { std::memcpy(out.data(), a.applied(), sizeof(double) * a.n_actions()); });
             return out;
           })
      .def("counterfactual_waiting",
           [](BoundAgent& a) { return locked(a, [&] { return a.counterfactual_waiting(); }); })
      .def("refresh_counterfactual",
           [](BoundAgent& a) {
             const std::size_t na = static_cast<std::size_t>(a.n_actions());
             return locked(a, [&] {
               const std::size_t K = static_cast<std::size_t>(a.refresh_counterfactual());
               auto acts = owned<double>({K, na});
               auto probes = owned<double>({K, na});
               std::memcpy(acts.data(), a.waiting_actions(0), sizeof(double) * K * na);
               std::memcpy(probes.data(), a.waiting_probes(0), sizeof(double) * K * na);
               return nb::make_tuple(acts, probes);
             });
           })
      .def("waiting_clusters",
           [](BoundAgent& a, int i) { return locked(a, [&] { return a.waiting_clusters(i); }); })
      .def("waiting_choice",
           [](BoundAgent& a, int i) { return locked(a, [&] { return a.waiting_choice(i); }); })
      .def("reward_counterfactual", [](BoundAgent& a, Vec plain, Vec probe) {
        locked(a, [&] {
          need(plain.shape(0) == probe.shape(0), "plain and probe differ in length");
          need(a.counterfactual_waiting() == 0 ||
                   static_cast<int>(plain.shape(0)) == a.waiting_clusters(0),
               "one payoff per cluster");
          a.reward_counterfactual(plain.data(), probe.data());
        });
      });
}

// The reward of a step cut by a time limit.
void def_truncation(AgentClass& c) {
  c.def(
      "reward_truncated",
      [](BoundAgent& a, double r, Vec next_x) {
        need(next_x.shape(0) == static_cast<std::size_t>(a.n_inputs()),
             "next_x has the wrong length");
        locked(a, [&] { a.reward_truncated(r, next_x.data()); });
      },
      nb::arg("r"), nb::arg("next_x"));
}

// Batches of inputs, the agent locked once (predict, fit, estimate).
void def_batches(AgentClass& c) {
  c.def(
       "predict",
       [](BoundAgent& a, Mat X) {
         need(X.shape(1) == static_cast<std::size_t>(a.n_inputs()), "X has the wrong width");
         const std::size_t n = X.shape(0);
         const std::size_t d = a.n_inputs(), na = a.n_actions();
         auto out = owned<double>({n, na});
         {
           // The agent stays locked from the first row to the last (one call, as
           // for other threads); Ctrl-C is checked between pieces of rows.
           ReleasedLock lock(a);
           in_pieces(n, 1024, [&](std::size_t b, std::size_t e) {
             a.predict(X.data() + b * d, static_cast<int>(e - b), out.data() + b * na);
           });
         }
         return out;
       },
       nb::arg("X"))
      .def(
          "fit",
          [](BoundAgent& a, Mat X, Mat Y, In<std::int64_t, nb::ndim<1>> order,
             In<std::uint8_t, nb::ndim<1>> held) {
            need(X.shape(1) == static_cast<std::size_t>(a.n_inputs()), "X has the wrong width");
            need(Y.shape(1) == static_cast<std::size_t>(a.n_actions()), "Y has the wrong width");
            need(X.shape(0) == Y.shape(0), "X and Y have different numbers of rows");
            const std::size_t n = X.shape(0), m = order.shape(0);
            // held: empty (no split), or one flag per row (1: held out).
            need(held.shape(0) == 0 || held.shape(0) == n, "held has the wrong length");
            for (std::size_t j = 0; j < m; ++j)
              need(order.data()[j] >= 0 && static_cast<std::size_t>(order.data()[j]) < n,
                   "order holds a row index out of range");
            const bool split = held.shape(0) == n && n > 0;
            ReleasedLock lock(a);
            for (std::size_t j = 0; j < m; ++j) {
              const std::size_t r = static_cast<std::size_t>(order.data()[j]);
              using Role = xcsrr::Agent::FitRole;
              const Role role = !split ? Role::Both : held.data()[r] ? Role::Evaluate : Role::Train;
              a.fit(X.data() + r * a.n_inputs(), Y.data() + r * a.n_actions(), role);
            }
          },
          nb::arg("X"), nb::arg("Y"), nb::arg("order"), nb::arg("held"))
      .def(
          "estimate",
          [](BoundAgent& a, Mat X) {
            need(X.shape(1) == static_cast<std::size_t>(a.n_inputs()), "X has the wrong width");
            const std::size_t n = X.shape(0);
            auto out = owned<double>({n, static_cast<std::size_t>(a.n_actions())});
            {
              ReleasedLock lock(a);
              a.estimate(X.data(), static_cast<int>(n), out.data());
            }
            return out;
          },
          nb::arg("X"));
}

// The last step's counters, the population and its direct edits.
void def_inspection(AgentClass& c) {
  c.def("last_stats",
        [](const BoundAgent& a) {
          const StepStats s = locked(a, [&] { return a.last_stats(); });
          nb::dict d;
          d["match_size"] = s.match_size;
          d["match_numerosity"] = s.match_numerosity;
          d["clusters"] = s.clusters;
          d["action_set_size"] = s.action_set_size;
          d["covered"] = s.covered;
          d["ga_runs"] = s.ga_runs;
          d["deleted"] = s.deleted;
          d["fallback"] = s.fallback;
          d["threshold"] = s.threshold;
          return d;
        })
      .def("population", &population)
      .def(
          "insert",
          [](BoundAgent& a, Vec g1, Vec g2, Vec action, double p, double e, double f, double exp,
             double ts, double as, int n) {
            need(g1.shape(0) == static_cast<std::size_t>(a.n_inputs()) &&
                     g2.shape(0) == static_cast<std::size_t>(a.n_inputs()),
                 "condition genes have the wrong length");
            need(action.shape(0) == static_cast<std::size_t>(a.n_actions()),
                 "action has the wrong length");
            return locked(a, [&] {
              return a.insert(g1.data(), g2.data(), action.data(), p, e, f, exp, ts, as, n);
            });
          },
          nb::arg("gene1"), nb::arg("gene2"), nb::arg("action"), nb::arg("prediction"),
          nb::arg("error"), nb::arg("fitness"), nb::arg("experience"), nb::arg("time_stamp"),
          nb::arg("set_size"), nb::arg("numerosity"))
      .def("clear", [](BoundAgent& a) { locked(a, [&] { a.clear(); }); })
      .def(
          "deletion_vote",
          [](const BoundAgent& a, int slot) {
            return locked(a, [&] {
              need(slot >= 0 && slot < a.capacity() && a.alive(slot), "no classifier in that slot");
              return a.deletion_vote(slot);
            });
          },
          nb::arg("slot"));
}

// Saving, loading and copying.
void def_saving(AgentClass& c) {
  c.def("serialize",
        [](const BoundAgent& a) {
          const std::string s = locked(a, [&] { return a.serialize(); });
          return nb::bytes(s.data(), s.size());
        })
      .def_static(
          "deserialize",
          [](nb::bytes b) {
            return new BoundAgent(Agent::deserialize(std::string(b.c_str(), b.size())));
          },
          nb::arg("data"))
      .def("copy", [](const BoundAgent& a) {
        return locked(a, [&] { return new BoundAgent(static_cast<const Agent&>(a)); });
      });
}

}  // namespace

void bind_agent(nb::module_& m) {
  // Every method that touches the agent's state holds its lock (agent_lock.hpp); the
  // shape, seed, parameters and bounds are fixed at construction and read unlocked.
  AgentClass c(m, "Agent");
  def_construction(c);
  def_stepping(c);
  def_counterfactual(c);
  def_truncation(c);
  def_batches(c);
  def_inspection(c);
  def_saving(c);
  m.attr("MAX_REWARD") = kMaxReward;
  m.attr("MAX_BOUND") = kMaxBound;
}

}  // namespace xcsrr::bindings
