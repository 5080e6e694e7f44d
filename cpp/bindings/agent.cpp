// SPDX-License-Identifier: MIT
#include "xcsrr/agent.hpp"

#include <nanobind/eigen/dense.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/string.h>

#include <cstring>

#include "bindings.hpp"
#include "params_convert.hpp"

namespace nb = nanobind;

namespace xcsrr::bindings {

namespace {

using Vec = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Mat = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

template <class T>
nb::ndarray<nb::numpy, T> owned(std::vector<std::size_t> shape) {
  std::size_t n = 1;
  for (auto s : shape) n *= s;
  T* data = new T[n > 0 ? n : 1]();
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<T*>(p); });
  return nb::ndarray<nb::numpy, T>(data, shape.size(), shape.data(), owner);
}

void need(bool ok, const char* msg) {
  if (!ok) throw nb::value_error(msg);
}

nb::dict population(const Agent& a) {
  const std::size_t n = a.macro_size(), d = a.n_inputs(), na = a.n_actions();
  auto lower = owned<double>({n, d}), upper = owned<double>({n, d});
  auto g1 = owned<double>({n, d}), g2 = owned<double>({n, d});
  auto action = owned<double>({n, na});
  auto slope = owned<double>({n, na, d});
  auto pred = owned<double>({n}), err = owned<double>({n}), fit = owned<double>({n});
  auto exp = owned<double>({n}), ts = owned<double>({n}), as = owned<double>({n});
  auto num = owned<std::int64_t>({n}), slot = owned<std::int64_t>({n});
  std::size_t r = 0;
  for (int s = 0; s < a.capacity(); ++s) {
    if (!a.alive(s)) continue;
    for (std::size_t i = 0; i < d; ++i) {
      lower.data()[r * d + i] = a.lower(s, i);
      upper.data()[r * d + i] = a.upper(s, i);
      g1.data()[r * d + i] = a.g1(s, i);
      g2.data()[r * d + i] = a.g2(s, i);
    }
    for (std::size_t k = 0; k < na; ++k) {
      action.data()[r * na + k] = a.action(s, k);
      for (std::size_t i = 0; i < d; ++i) slope.data()[(r * na + k) * d + i] = a.slope(s, k, i);
    }
    pred.data()[r] = a.prediction(s);
    err.data()[r] = a.error(s);
    fit.data()[r] = a.fitness(s);
    exp.data()[r] = a.experience(s);
    ts.data()[r] = a.time_stamp(s);
    as.data()[r] = a.set_size(s);
    num.data()[r] = a.numerosity(s);
    slot.data()[r] = s;
    ++r;
  }
  nb::dict out;
  out["lower"] = lower;
  out["upper"] = upper;
  out["gene1"] = g1;
  out["gene2"] = g2;
  out["action"] = action;
  out["slope"] = slope;
  out["prediction"] = pred;
  out["error"] = err;
  out["fitness"] = fit;
  out["experience"] = exp;
  out["time_stamp"] = ts;
  out["set_size"] = as;
  out["numerosity"] = num;
  out["slot"] = slot;
  return out;
}

}  // namespace

void bind_agent(nb::module_& m) {
  nb::class_<Agent>(m, "Agent")
      .def(
          "__init__",
          [](Agent* self, const std::map<std::string, double>& params,
             const Eigen::MatrixX2d& input_bounds, const Eigen::MatrixX2d& action_bounds,
             std::uint64_t seed) {
            new (self) Agent(params_from_map(params), input_bounds, action_bounds, seed);
          },
          nb::arg("params"), nb::arg("input_bounds"), nb::arg("action_bounds"), nb::arg("seed"))
      .def_prop_ro("n_inputs", &Agent::n_inputs)
      .def_prop_ro("n_actions", &Agent::n_actions)
      .def_prop_ro("time", &Agent::time)
      .def_prop_ro("seed", &Agent::seed)
      .def_prop_ro("macro_size", &Agent::macro_size)
      .def_prop_ro("micro_size", &Agent::micro_size)
      .def_prop_ro("input_bounds", &Agent::input_bounds)
      .def_prop_ro("action_bounds", &Agent::action_bounds)
      .def("params", [](const Agent& a) { return params_to_map(a.params()); })
      .def(
          "act",
          [](Agent& a, Vec x, bool explore, bool learn) {
            need(x.shape(0) == static_cast<std::size_t>(a.n_inputs()), "x has the wrong length");
            auto out = owned<double>({static_cast<std::size_t>(a.n_actions())});
            const double* r = a.act(x.data(), explore, learn);
            std::memcpy(out.data(), r, sizeof(double) * a.n_actions());
            return out;
          },
          nb::arg("x"), nb::arg("explore"), nb::arg("learn"))
      .def("reward", &Agent::reward, nb::arg("r"), nb::arg("done"))
      .def(
          "reward_truncated",
          [](Agent& a, double r, Vec next_x) {
            need(next_x.shape(0) == static_cast<std::size_t>(a.n_inputs()),
                 "next_x has the wrong length");
            a.reward_truncated(r, next_x.data());
          },
          nb::arg("r"), nb::arg("next_x"))
      .def(
          "predict",
          [](Agent& a, Mat X) {
            need(X.shape(1) == static_cast<std::size_t>(a.n_inputs()), "X has the wrong width");
            const std::size_t n = X.shape(0);
            auto out = owned<double>({n, static_cast<std::size_t>(a.n_actions())});
            {
              nb::gil_scoped_release release;
              a.predict(X.data(), static_cast<int>(n), out.data());
            }
            return out;
          },
          nb::arg("X"))
      .def("last_stats",
           [](const Agent& a) {
             const StepStats& s = a.last_stats();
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
          [](Agent& a, Vec g1, Vec g2, Vec action, double p, double e, double f, double exp,
             double ts, double as, int n) {
            need(g1.shape(0) == static_cast<std::size_t>(a.n_inputs()) &&
                     g2.shape(0) == static_cast<std::size_t>(a.n_inputs()),
                 "condition genes have the wrong length");
            need(action.shape(0) == static_cast<std::size_t>(a.n_actions()),
                 "action has the wrong length");
            return a.insert(g1.data(), g2.data(), action.data(), p, e, f, exp, ts, as, n);
          },
          nb::arg("gene1"), nb::arg("gene2"), nb::arg("action"), nb::arg("prediction"),
          nb::arg("error"), nb::arg("fitness"), nb::arg("experience"), nb::arg("time_stamp"),
          nb::arg("set_size"), nb::arg("numerosity"))
      .def("clear", &Agent::clear)
      .def(
          "deletion_vote",
          [](const Agent& a, int slot) {
            need(slot >= 0 && slot < a.capacity() && a.alive(slot), "no classifier in that slot");
            return a.deletion_vote(slot);
          },
          nb::arg("slot"))
      .def("serialize",
           [](const Agent& a) {
             const std::string s = a.serialize();
             return nb::bytes(s.data(), s.size());
           })
      .def_static(
          "deserialize",
          [](nb::bytes b) { return Agent::deserialize(std::string(b.c_str(), b.size())); },
          nb::arg("data"))
      .def("copy", [](const Agent& a) { return Agent(a); });
  m.attr("MAX_REWARD") = kMaxReward;
}

}  // namespace xcsrr::bindings
