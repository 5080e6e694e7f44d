// SPDX-License-Identifier: MIT
#include "loop/loop.hpp"

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>

#include "bindings/agent_lock.hpp"
#include "bindings/bindings.hpp"
#include "bindings/interrupt.hpp"
#include "bindings/ndarray.hpp"
#include "xcsrr/agent.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace xcsrr::bindings {

namespace {

// A trace as a dict of NumPy arrays.
nb::dict trace_dict(loop::Trace&& t) {
  nb::dict d;
  const std::size_t n = static_cast<std::size_t>(t.steps);
  d["obs"] = to_numpy(std::move(t.obs), {n, static_cast<std::size_t>(t.n_obs)});
  d["action"] = to_numpy(std::move(t.action), {n, static_cast<std::size_t>(t.n_act)});
  d["reward"] = to_numpy(std::move(t.reward), {n});
  d["hip_force"] = to_numpy(std::move(t.hip_force), {n, 3});
  d["hip_torque"] = to_numpy(std::move(t.hip_torque), {n, 3});
  d["disturbance"] = to_numpy(std::move(t.disturbance), {n, 3});
  d["q"] = to_numpy(std::move(t.q), {n, static_cast<std::size_t>(t.n_joints)});
  d["qd"] = to_numpy(std::move(t.qd), {n, static_cast<std::size_t>(t.n_joints)});
  if (t.n_input > 0)
    d["input"] = to_numpy(std::move(t.input), {n, static_cast<std::size_t>(t.n_input)});
  if (t.n_input > 0)
    d["command"] = to_numpy(std::move(t.command), {n, static_cast<std::size_t>(t.n_act)});
  if (t.n_input > 0) d["phase"] = t.phase;
  if (t.n_input > 0)
    d["pending"] = to_numpy(std::move(t.pending), {static_cast<std::size_t>(t.n_pending),
                                                   static_cast<std::size_t>(t.n_input + t.n_act)});
  return d;
}

// Rows [at, at + part.steps) of a trace allocated for the whole run: a piece's trace.
void append(loop::Trace& t, std::size_t at, const loop::Trace& part) {
  auto put = [&](std::vector<double>& all, const std::vector<double>& p, std::size_t width) {
    std::copy(p.begin(), p.end(), all.begin() + at * width);
  };
  put(t.obs, part.obs, t.n_obs);
  put(t.action, part.action, t.n_act);
  put(t.reward, part.reward, 1);
  put(t.hip_force, part.hip_force, 3);
  put(t.hip_torque, part.hip_torque, 3);
  put(t.disturbance, part.disturbance, 3);
  put(t.q, part.q, t.n_joints);
  put(t.qd, part.qd, t.n_joints);
}

void check_steps(int steps) {
  if (steps < 0) throw nb::value_error("steps must be >= 0");
}

}  // namespace

void bind_loop(nb::module_& m) {
  m.def(
      "run_agent",
      [](BoundAgent& agent, sim::Plant& plant, int steps, bool learn, bool explore, int episode,
         double smooth, std::vector<double> u0, int decision, const std::string& input,
         const std::string& drive, const std::string& reward, double ahead,
         std::vector<double> pending, int stride, int phase) {
        check_steps(steps);
        loop::LoopOptions o;
        if (input == "disturbance")
          o.input = loop::LoopOptions::Input::Disturbance;
        else if (input != "observation")
          throw nb::value_error(
              ("input must be 'observation' or 'disturbance', got '" + input + "'").c_str());
        if (drive == "force")
          o.drive = loop::LoopOptions::Drive::Force;
        else if (drive != "direct")
          throw nb::value_error(("drive must be 'direct' or 'force', got '" + drive + "'").c_str());
        if (reward == "hindsight")
          o.reward = loop::LoopOptions::Reward::Hindsight;
        else if (reward == "counterfactual")
          o.reward = loop::LoopOptions::Reward::Counterfactual;
        else if (reward != "measured")
          throw nb::value_error(
              ("reward must be 'measured', 'hindsight' or 'counterfactual', got '" + reward + "'")
                  .c_str());
        o.ahead = ahead;
        o.pending = std::move(pending);
        o.stride = stride;
        o.phase = phase;
        o.learn = learn, o.explore = explore, o.episode = episode;
        o.smooth = smooth;
        o.u0 = std::move(u0);
        o.decision = decision;
        loop::Trace t;
        {
          ReleasedLock lock(agent);  // the GIL released, the agent locked
          t = loop::run_agent(agent, plant, steps, o);
        }
        return trace_dict(std::move(t));
      },
      "agent"_a, "plant"_a, "steps"_a, "learn"_a = true, "explore"_a = true, "episode"_a = 1,
      "smooth"_a = 1.0, "u0"_a = std::vector<double>(), "decision"_a = 1, "input"_a = "observation",
      "drive"_a = "direct", "reward"_a = "measured", "ahead"_a = 1.0,
      "pending"_a = std::vector<double>(), "stride"_a = 1, "phase"_a = 0,
      "Run agent and plant together for steps control steps (GIL released); returns the trace.");
  m.def(
      "run_actions",
      [](sim::Plant& plant, const In<double>& actions) {
        if (actions.ndim() != 2 || static_cast<int>(actions.shape(1)) != plant.n_act())
          throw nb::value_error("actions must have shape (steps, n_act)");
        const int steps = static_cast<int>(actions.shape(0));
        const std::size_t na = plant.n_act();
        const double* a = actions.data();
        // Every action checked before the first step (the plant is not stepped at all on
        // bad input); then the steps in pieces, Ctrl-C checked between them.
        for (std::size_t i = 0; i < static_cast<std::size_t>(steps) * na; ++i)
          if (!std::isfinite(a[i])) throw nb::value_error("actions is not finite");
        loop::Trace t;
        {
          nb::gil_scoped_release release;
          t.allocate(plant, steps);
          in_pieces(steps, 4096, [&](std::size_t b, std::size_t e) {
            append(t, b, loop::run_actions(plant, a + b * na, static_cast<int>(e - b)));
          });
        }
        return trace_dict(std::move(t));
      },
      "plant"_a, "actions"_a, "Replay an action sequence (steps, n_act); returns the trace.");
  m.def(
      "run_linear",
      [](sim::Plant& plant, const In<double>& K, int steps) {
        check_steps(steps);
        if (K.ndim() != 2 || static_cast<int>(K.shape(0)) != plant.n_act() ||
            static_cast<int>(K.shape(1)) != loop::n_features(plant))
          throw nb::value_error("K must have shape (n_act, n_features)");
        loop::Trace t;
        {
          nb::gil_scoped_release release;
          t = loop::run_linear(plant, K.data(), steps);
        }
        return trace_dict(std::move(t));
      },
      "plant"_a, "K"_a, "steps"_a,
      "Run u = clip(-K z, -1, 1) on the features z of feature_names(); returns the trace.");
  m.def("feature_names", &loop::feature_names, "plant"_a);
}

}  // namespace xcsrr::bindings
