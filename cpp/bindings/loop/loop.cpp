// SPDX-License-Identifier: MIT
#include "loop/loop.hpp"

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <memory>
#include <stdexcept>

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
  d["sensor_force"] = to_numpy(std::move(t.sensor_force), {n, 3});
  d["sensor_torque"] = to_numpy(std::move(t.sensor_torque), {n, 3});
  d["disturbance"] = to_numpy(std::move(t.disturbance), {n, 3});
  d["q"] = to_numpy(std::move(t.q), {n, static_cast<std::size_t>(t.n_joints)});
  d["qd"] = to_numpy(std::move(t.qd), {n, static_cast<std::size_t>(t.n_joints)});
  if (t.n_input > 0)
    d["input"] = to_numpy(std::move(t.input), {n, static_cast<std::size_t>(t.n_input)});
  if (t.n_input > 0)
    d["command"] = to_numpy(std::move(t.command), {n, static_cast<std::size_t>(t.n_act)});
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
  put(t.sensor_force, part.sensor_force, 3);
  put(t.sensor_torque, part.sensor_torque, 3);
  put(t.disturbance, part.disturbance, 3);
  put(t.q, part.q, t.n_joints);
  put(t.qd, part.qd, t.n_joints);
}

void check_steps(int steps) {
  if (steps < 0) throw nb::value_error("steps must be >= 0");
}

// A payoff model written in Python (loop.run_agent's model= docstring gives the
// protocol): its methods run with the GIL taken for each call. A Python exception in
// them ends the run as a RuntimeError naming the method and the exception.
class PyPayoffModel final : public loop::PayoffModel {
 public:
  explicit PyPayoffModel(nb::object m) : m_(std::move(m)) {}

  void begin(const sim::Plant& plant, bool force_drive, const double* command, bool learn,
             double* estimate) override {
    (void)force_drive;
    na_ = plant.n_act();
    obs_.resize(plant.n_obs());
    plant.observe(obs_.data());
    call("begin", estimate, na_, [&] {
      return m_.attr("begin")(copy_numpy(obs_.data(), obs_.size()), copy_numpy(command, na_),
                              learn);
    });
  }
  void update(const sim::Plant& plant, const double* command, double reward, bool learn,
              double* estimate) override {
    plant.observe(obs_.data());
    call("update", estimate, na_, [&] {
      return m_.attr("update")(copy_numpy(obs_.data(), obs_.size()), copy_numpy(command, na_),
                               reward, learn);
    });
  }
  void payoff(const double* commands, int K, const double* estimate, double* payoffs) override {
    call("payoff", payoffs, K, [&] {
      auto c = owned<double>({static_cast<std::size_t>(K), static_cast<std::size_t>(na_)});
      std::copy(commands, commands + static_cast<std::size_t>(K) * na_, c.data());
      return m_.attr("payoff")(c, copy_numpy(estimate, na_));
    });
  }

 private:
  // Calls f with the GIL, writes its n values to out; errors as std::runtime_error.
  template <class F>
  void call(const char* what, double* out, int n, F&& f) {
    std::string err;
    {
      nb::gil_scoped_acquire gil;
      try {
        nb::object r = f();
        auto v = nb::cast<std::vector<double>>(
            nb::module_::import_("numpy")
                .attr("ravel")(nb::module_::import_("numpy").attr("asarray")(r, "float64"))
                .attr("tolist")());
        if (static_cast<int>(v.size()) != n) {
          err = std::string("payoff model: ") + what + "() returned " + std::to_string(v.size()) +
                " values, not " + std::to_string(n);
        } else {
          for (int i = 0; i < n; ++i) {
            if (!std::isfinite(v[i])) {
              err = std::string("payoff model: ") + what + "() returned a non-finite value";
              break;
            }
            out[i] = v[i];
          }
        }
      } catch (nb::python_error& e) {
        // The exception's type and message, not its traceback.
        err = std::string("payoff model: ") + what + "() raised " +
              nb::cast<std::string>(e.type().attr("__name__")) + ": " +
              nb::cast<std::string>(nb::str(e.value()));
      } catch (std::exception& e) {
        err = std::string("payoff model: ") + what + "(): " + e.what();
      }
    }
    if (!err.empty()) throw std::runtime_error(err);
  }
  nb::object m_;
  int na_ = 0;
  std::vector<double> obs_;
};

// The payoff model of run_agent's model= argument: none (the plant's own), an
// IdentifiedModel, or a Python object with the protocol (held by py for the run).
loop::PayoffModel* payoff_model(nb::object model, std::unique_ptr<PyPayoffModel>& py) {
  if (model.is_none()) return nullptr;
  loop::IdentifiedModel* im = nullptr;
  if (nb::try_cast(model, im) && im) return im;
  for (const char* m : {"begin", "update", "payoff"})
    if (!nb::hasattr(model, m))
      throw nb::type_error((std::string("model must be an IdentifiedModel or have begin(), "
                                        "update() and payoff(); it has no ") +
                            m + "()")
                               .c_str());
  py = std::make_unique<PyPayoffModel>(model);
  return py.get();
}

// The loop's three modes: names to values and back.
loop::LoopOptions::Input input_of(const std::string& v) {
  if (v == "observation") return loop::LoopOptions::Input::Observation;
  if (v == "disturbance") return loop::LoopOptions::Input::Disturbance;
  throw nb::value_error(("input must be 'observation' or 'disturbance', got '" + v + "'").c_str());
}
loop::LoopOptions::Drive drive_of(const std::string& v) {
  if (v == "direct") return loop::LoopOptions::Drive::Direct;
  if (v == "force") return loop::LoopOptions::Drive::Force;
  throw nb::value_error(("drive must be 'direct' or 'force', got '" + v + "'").c_str());
}
loop::LoopOptions::Reward reward_of(const std::string& v) {
  if (v == "measured") return loop::LoopOptions::Reward::Measured;
  if (v == "hindsight") return loop::LoopOptions::Reward::Hindsight;
  if (v == "counterfactual") return loop::LoopOptions::Reward::Counterfactual;
  throw nb::value_error(
      ("reward must be 'measured', 'hindsight' or 'counterfactual', got '" + v + "'").c_str());
}
const char* name_of(loop::LoopOptions::Input v) {
  return v == loop::LoopOptions::Input::Disturbance ? "disturbance" : "observation";
}
const char* name_of(loop::LoopOptions::Drive v) {
  return v == loop::LoopOptions::Drive::Force ? "force" : "direct";
}
const char* name_of(loop::LoopOptions::Reward v) {
  switch (v) {
    case loop::LoopOptions::Reward::Hindsight:
      return "hindsight";
    case loop::LoopOptions::Reward::Counterfactual:
      return "counterfactual";
    default:
      return "measured";
  }
}

// The loop's options (loop.hpp's LoopOptions but the credit, the model and the stop
// check, which run_agent takes): xcsrr.loop.options() sets them by name and checks them.
void bind_options(nb::module_& m) {
  using O = loop::LoopOptions;
  nb::class_<O>(m, "LoopOptions", "The options of run_agent (cpp/loop/loop.hpp).")
      .def(nb::init<>())
      .def_rw("learn", &O::learn)
      .def_rw("explore", &O::explore)
      .def_rw("episode", &O::episode)
      .def_rw("smooth", &O::smooth)
      .def_rw("u0", &O::u0)
      .def_rw("decision", &O::decision)
      .def_prop_rw(
          "input", [](const O& o) { return name_of(o.input); },
          [](O& o, const std::string& v) { o.input = input_of(v); })
      .def_prop_rw(
          "drive", [](const O& o) { return name_of(o.drive); },
          [](O& o, const std::string& v) { o.drive = drive_of(v); })
      .def_prop_rw(
          "reward", [](const O& o) { return name_of(o.reward); },
          [](O& o, const std::string& v) { o.reward = reward_of(v); })
      .def("check", &O::check, "Raise ValueError for an option out of its range.");
}

nb::dict run_agent(BoundAgent& agent, sim::Plant& plant, int steps, const loop::LoopOptions& opt,
                   loop::CounterfactualCredit* credit, nb::object model) {
  check_steps(steps);
  loop::LoopOptions o = opt;
  std::unique_ptr<PyPayoffModel> py;
  o.model = payoff_model(model, py);
  o.credit = credit;
  loop::Trace t;
  bool stopped = false;
  {
    ReleasedLock lock(agent);  // the GIL released, the agent locked
    o.stop = signal_check();   // Ctrl-C
    try {
      t = loop::run_agent(agent, plant, steps, o);
    } catch (const loop::Stopped&) {
      stopped = true;
    }
  }
  if (stopped) throw nb::python_error();
  return trace_dict(std::move(t));
}

// The counterfactual credit's state (cpp/loop/credit.hpp), carried by the caller from
// run to run; push and mean serve a loop stepped from Python (loop.run_credit).
void bind_credit(nb::module_& m) {
  using C = loop::CounterfactualCredit;
  auto rows = [](const C& c) {
    std::vector<double> r = c.rows();
    return to_numpy(std::move(r),
                    {static_cast<std::size_t>(c.open()), static_cast<std::size_t>(c.width())});
  };
  auto restore = [](C& c, const In<double>& r, int phase) {
    if (r.ndim() != 2) throw nb::value_error("rows must have shape (open, n_input + n_act)");
    std::vector<double> v(r.data(), r.data() + r.shape(0) * r.shape(1));
    c.restore(v, static_cast<int>(r.shape(0) ? r.shape(1) : 0), phase);
  };
  nb::class_<C>(m, "CounterfactualCredit",
                "The counterfactual credit's look-ahead, open rows and phase "
                "(cpp/loop/credit.hpp; xcsrr.loop.CounterfactualCredit).")
      .def(nb::init<double, int>(), "ahead"_a = 1.0, "stride"_a = 1)
      .def_prop_ro("ahead", &C::ahead)
      .def_prop_ro("stride", &C::stride)
      .def_prop_ro("horizon", &C::horizon)
      .def_prop_ro("phase", &C::phase)
      .def_prop_ro("open", &C::open)
      .def_prop_ro("waiting", &C::waiting)
      .def_prop_ro("learns_next", &C::learns_next)
      .def_prop_ro(
          "weights", [](const C& c) { return copy_numpy(c.weights().data(), c.weights().size()); },
          nb::rv_policy::move)
      .def_prop_ro("rows", rows, nb::rv_policy::move)
      .def("restore", restore, "rows"_a, "phase"_a)
      .def("clear", &C::clear)
      .def(
          "start",
          [](C& c, BoundAgent& agent) {
            HeldLock lock(agent);
            c.start(agent, agent.n_inputs(), agent.n_actions());
          },
          "agent"_a)
      .def(
          "push",
          [](C& c, const In<double>& input, const In<double>& estimate) {
            if (input.ndim() != 1 || estimate.ndim() != 1)
              throw nb::value_error("push(input, estimate): two vectors");
            if (!c.push(input.data(), static_cast<int>(input.shape(0)), estimate.data(),
                        static_cast<int>(estimate.shape(0))))
              return nb::object(nb::none());
            return nb::cast(copy_numpy(c.mean(), estimate.shape(0)));
          },
          "input"_a, "estimate"_a)
      .def(
          "save",
          [](const C& c, nb::handle agent) {
            // An XCSRR or its core.
            BoundAgent* ap = nullptr;
            if (!nb::try_cast(nb::hasattr(agent, "_core") ? agent.attr("_core") : agent, ap) || !ap)
              throw nb::type_error("save(agent): agent must be an XCSRR");
            BoundAgent& a = *ap;
            std::string b;
            {
              HeldLock lock(a);
              b = c.save(a);
            }
            return nb::bytes(b.data(), b.size());
          },
          "agent"_a, "The credit and its agent (its waiting decisions with it) as one image.")
      .def_static(
          "_resume",
          [](nb::bytes b) {
            std::string agent;
            C c = C::resume(std::string(b.c_str(), b.size()), agent);
            return nb::make_tuple(c, nb::bytes(agent.data(), agent.size()));
          },
          "data"_a, "The credit of a saved image and its agent's bytes.")
      .def("__getstate__",
           [rows](const C& c) { return nb::make_tuple(c.ahead(), c.stride(), rows(c), c.phase()); })
      .def("__setstate__", [restore](C& c, const nb::tuple& t) {
        new (&c) C(nb::cast<double>(t[0]), nb::cast<int>(t[1]));
        restore(c, nb::cast<In<double>>(t[2]), nb::cast<int>(t[3]));
      });
}

// The runs of a plant: with an agent, an action sequence or a linear law.
void bind_runs(nb::module_& m) {
  m.def("run_agent", &run_agent, "agent"_a, "plant"_a, "steps"_a, "options"_a,
        "credit"_a = nb::none(), "model"_a = nb::none(),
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
        bool stopped = false;
        {
          nb::gil_scoped_release release;
          try {
            t = loop::run_linear(plant, K.data(), steps, signal_check());  // Ctrl-C
          } catch (const loop::Stopped&) {
            stopped = true;
          }
        }
        if (stopped) throw nb::python_error();
        return trace_dict(std::move(t));
      },
      "plant"_a, "K"_a, "steps"_a,
      "Run u = clip(-K z, -1, 1) on the features z of feature_names(); returns the trace.");
  m.def("feature_names", &loop::feature_names, "plant"_a);
}

using ModelClass = nb::class_<loop::IdentifiedModel>;

// The Python payoff-model protocol (loop.run_credit), on the observation.
void def_model_protocol(ModelClass& c) {
  c.def(
       "begin",
       [](loop::IdentifiedModel& m, const In<double>& obs, const In<double>& command, bool learn) {
         need(obs.ndim() == 1 && command.ndim() == 1 && command.shape(0) == 1,
              "begin(obs, command): a vector and one command value");
         const auto& o = m.options();
         need(m.n_obs() >= 0 ||
                  (std::isfinite(o.low) && std::isfinite(o.high) && std::isfinite(o.dt)),
              "the first begin() on an observation needs the model's low and high (the "
              "load's range) and dt (the control step)");
         double est = 0.0;
         m.begin_obs(static_cast<int>(obs.shape(0)), o.low, o.high, o.dt, obs.data(),
                     command.data(), learn, &est);
         return copy_numpy(&est, 1);
       },
       "obs"_a, "command"_a, "learn"_a = true, nb::rv_policy::move)
      .def(
          "update",
          [](loop::IdentifiedModel& m, const In<double>& obs, const In<double>& command,
             double reward, bool learn) {
            need(m.n_obs() >= 0, "update() before begin()");
            need(obs.ndim() == 1 && static_cast<int>(obs.shape(0)) == m.n_obs() &&
                     command.ndim() == 1 && command.shape(0) == 1,
                 "update(obs, command, ...): the begun observation's size and one command");
            double est = 0.0;
            m.update_obs(obs.data(), command.data(), reward, learn, &est);
            return copy_numpy(&est, 1);
          },
          "obs"_a, "command"_a, "reward"_a, "learn"_a = true, nb::rv_policy::move)
      .def(
          "excite",
          [](loop::IdentifiedModel& m, const In<double>& command) {
            need(command.ndim() == 1 && command.shape(0) == 1, "excite(command): one value");
            double c = command.data()[0];
            m.excite(&c);
            return copy_numpy(&c, 1);
          },
          "command"_a, nb::rv_policy::move)
      .def(
          "payoff",
          [](loop::IdentifiedModel& m, const In<double>& commands, const In<double>& estimate) {
            need(commands.ndim() == 2 && commands.shape(1) == 1 && estimate.ndim() == 1 &&
                     estimate.shape(0) == 1,
                 "payoff(commands, estimate): commands of shape (K, 1), one estimate value");
            const std::size_t K = commands.shape(0);
            std::vector<double> out(K);
            m.payoff(commands.data(), static_cast<int>(K), estimate.data(), out.data());
            return to_numpy(std::move(out), {K});
          },
          "commands"_a, "estimate"_a, nb::rv_policy::move);
}

// What the model has identified, for inspection and tests.
void def_model_state(ModelClass& c) {
  c.def_prop_ro(
       "theta",
       [](const loop::IdentifiedModel& m) {
         return copy_numpy(m.theta().data(), m.theta().size());
       },
       nb::rv_policy::move)
      .def_prop_ro(
          "phi",
          [](const loop::IdentifiedModel& m) { return copy_numpy(m.phi().data(), m.phi().size()); },
          nb::rv_policy::move)
      .def_prop_ro(
          "command_fit",
          [](const loop::IdentifiedModel& m) {
            return copy_numpy(m.command_fit().data(), m.command_fit().size());
          },
          nb::rv_policy::move)
      .def_prop_ro("acceleration_response", &loop::IdentifiedModel::acceleration_response)
      .def_prop_ro("gain", &loop::IdentifiedModel::gain)
      .def_prop_ro("limit", [](const loop::IdentifiedModel& m) { return m.options().limit; })
      .def_prop_ro("samples", &loop::IdentifiedModel::samples)
      .def("reward_of", &loop::IdentifiedModel::reward_of, "load"_a)
      .def("state", [](const loop::IdentifiedModel& m) {
        std::vector<double> s = m.state();
        const std::size_t n = s.size();
        return to_numpy(std::move(s), {n});
      });
}

void bind_identified_model(nb::module_& m) {
  ModelClass c(m, "IdentifiedModel",
               "A payoff model identified online from measured data "
               "(cpp/loop/payoff.hpp; xcsrr.loop.IdentifiedModel).");
  c.def(
      "__init__",
      [](loop::IdentifiedModel* self, int load, int actuation, std::vector<int> others,
         bool acceleration, int bins, double forgetting, double limit, int warmup, double prior,
         double dt, double low, double high, double dither, std::uint64_t seed) {
        loop::IdentifiedModel::Options o;
        o.load = load, o.actuation = actuation, o.others = std::move(others);
        o.acceleration = acceleration, o.bins = bins, o.forgetting = forgetting;
        o.limit = limit, o.warmup = warmup, o.prior = prior, o.dt = dt, o.dither = dither,
        o.seed = seed, o.low = low, o.high = high;
        new (self) loop::IdentifiedModel(o);
      },
      "load"_a = 0, "actuation"_a = 2, "others"_a = std::vector<int>(), "acceleration"_a = false,
      "bins"_a = 256, "forgetting"_a = 1.0, "limit"_a = 1.5, "warmup"_a = 50, "prior"_a = 1e3,
      "dt"_a = std::nan(""), "low"_a = std::nan(""), "high"_a = std::nan(""), "dither"_a = 0.0,
      "seed"_a = 0);
  def_model_protocol(c);
  def_model_state(c);
}

}  // namespace

void bind_loop(nb::module_& m) {
  bind_options(m);
  bind_credit(m);
  bind_runs(m);
  bind_identified_model(m);
}

}  // namespace xcsrr::bindings
