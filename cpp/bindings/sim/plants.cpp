// SPDX-License-Identifier: MIT
#include "sim/plants.inc"

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <type_traits>
#include <variant>

#include "bindings/bindings.hpp"
#include "bindings/ndarray.hpp"
#include "common/scene.hpp"
#include "sim/disturbance.hpp"
#include "sim/plant_table.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace xcsrr::bindings {

namespace {

using sim::Plant;

// An action array of the plant's shape, else ValueError.
const double* action_ptr(const Plant& p, const In<double>& a, const char* what = "action") {
  if (a.ndim() != 1 || static_cast<int>(a.shape(0)) != p.n_act())
    throw nb::value_error(
        (std::string(what) + " must have shape (" + std::to_string(p.n_act()) + ",)").c_str());
  return a.data();
}

// A vector of n values filled by fill(out).
template <class Fill>
Out<double> vector_of(int n, Fill fill) {
  std::vector<double> v(static_cast<std::size_t>(n));
  fill(v.data());
  return to_numpy(std::move(v), {v.size()});
}

// The disturbance laws and streams.
void bind_disturbance(nb::module_& m) {
  nb::class_<sim::DisturbanceParams> dp(m, "DisturbanceParams",
                                        "Law of one disturbance force (see docs/physics.md).");
  dp.def(nb::init<>())
      .def_rw("mode", &sim::DisturbanceParams::mode, "0: steps, 1: cycles")
      .def_rw("max", &sim::DisturbanceParams::max)
      .def_rw("hold", &sim::DisturbanceParams::hold)
      .def_rw("smooth", &sim::DisturbanceParams::smooth)
      .def_rw("symmetric", &sim::DisturbanceParams::symmetric)
      .def_rw("f_lo", &sim::DisturbanceParams::f_lo)
      .def_rw("f_hi", &sim::DisturbanceParams::f_hi)
      .def_rw("scale", &sim::DisturbanceParams::scale)
      .def(
          "check",
          [](const sim::DisturbanceParams& p) {
            sim::check_disturbance(p, "disturbance parameter ");
          },
          "Raise ValueError naming the first field out of its range.");

  nb::class_<sim::Disturbance>(m, "Disturbance", "A seeded disturbance stream.")
      .def(nb::init<const sim::DisturbanceParams&, std::uint64_t>(), "params"_a, "seed"_a)
      .def("next", &sim::Disturbance::next, "dt"_a)
      .def(
          "sample",
          [](sim::Disturbance& d, double dt, int n) {
            if (n < 0) throw nb::value_error("n must be >= 0");
            std::vector<double> v(static_cast<std::size_t>(n));
            for (auto& x : v) x = d.next(dt);
            return to_numpy(std::move(v), {static_cast<std::size_t>(n)});
          },
          "dt"_a, "n"_a, "The next n values at step dt.");
  m.def("stream_seed", &sim::stream_seed, "seed"_a, "axis"_a);
}

// A plant's parameters (P::fields(): every field read-write; a disturbance law by
// reference, so that p.disturbance.max = 5 sets it) and check().
template <class P>
void bind_params(nb::module_& m, const char* name) {
  nb::class_<P> c(m, name, P::kDoc);
  c.def(nb::init<>());
  for (const sim::ParamField<P>& f : P::fields())
    std::visit(
        [&](auto member) {
          using V = std::remove_reference_t<decltype(std::declval<P&>().*member)>;
          auto set = [member](P& p, const V& v) { p.*member = v; };
          if constexpr (std::is_class_v<V>)
            c.def_prop_rw(
                f.name, [member](P& p) -> V& { return p.*member; }, set,
                nb::rv_policy::reference_internal);
          else
            c.def_prop_rw(
                f.name, [member](const P& p) { return p.*member; }, set);
        },
        f.member);
  c.def(
      "check", [](const P& p) { check_params(p); },
      "Raise ValueError naming the first field out of its range.");
}

using PlantClass = nb::class_<Plant>;

// Stepping a plant, and what its model computes (disturbance estimate, force drive,
// hindsight reward).
void def_plant_steps(PlantClass& c) {
  c.def("reset", &Plant::reset, "seed"_a,
        "Rebuild at the initial state; seed selects the disturbances.")
      .def(
          "step", [](Plant& p, const In<double>& a) { return p.step(action_ptr(p, a)); },
          "action"_a, "One control step (action in [-1, 1], clipped); returns the reward.")
      .def(
          "step_into",
          [](Plant& p, const In<double>& a, InOut<double> out) {
            if (out.ndim() != 1 || static_cast<int>(out.shape(0)) != p.n_obs() + sim::kStepInfoSize)
              throw nb::value_error(
                  ("out must have shape (n_obs + " + std::to_string(sim::kStepInfoSize) + ",)")
                      .c_str());
            return sim::step_into(p, action_ptr(p, a), out.data());
          },
          "action"_a, "out"_a,
          "Step, then write observation, sensor force, sensor torque, disturbance into out "
          "(n_obs + STEP_INFO_SIZE values); returns the reward.")
      .def("observe",
           [](const Plant& p) { return vector_of(p.n_obs(), [&](double* o) { p.observe(o); }); })
      .def(
          "estimate_disturbance",
          [](const Plant& p) {
            return vector_of(p.n_act(), [&](double* o) {
              if (!p.estimate_disturbance(o))
                throw nb::value_error(
                    ("the " + p.name() + " plant has no disturbance estimate").c_str());
            });
          },
          "The disturbance force (N) along each driven axis estimated from the sensor's load "
          "over the last step and the joint positions through the plant's model.")
      .def(
          "force_drive",
          [](const Plant& p, const In<double>& force) {
            const double* f = action_ptr(p, force, "force");
            return vector_of(p.n_act(), [&](double* o) {
              if (!p.force_drive(f, o))
                throw nb::value_error(("the " + p.name() + " plant has no force drive").c_str());
            });
          },
          "force"_a,
          "The action (n_act values in [-1, 1]) that makes each driven joint exert force (N) at "
          "the current state, through the plant's force-mode driver (the rig's: docs/physics.md).")
      .def(
          "hindsight_reward",
          [](const Plant& p, const In<double>& command, const In<double>& disturbance) {
            double r = 0.0;
            if (!p.hindsight_reward(action_ptr(p, command, "command"),
                                    action_ptr(p, disturbance, "disturbance"), &r))
              throw nb::value_error(("the " + p.name() + " plant has no hindsight reward").c_str());
            return r;
          },
          "command"_a, "disturbance"_a,
          "The reward command would earn against a disturbance (N per driven axis) with the "
          "driven joints at rest, through the plant's model of its driven axes (command in "
          "the plant's units: docs/physics.md).");
}

// A plant's state: sizes, bounds, the sensor, the joints, time and the scene.
void def_plant_state(PlantClass& c) {
  c.def_prop_ro("n_obs", &Plant::n_obs)
      .def_prop_ro("n_act", &Plant::n_act)
      .def_prop_ro("n_joints", &Plant::n_joints)
      .def_prop_ro(
          "obs_low", [](const Plant& p) { return copy_numpy(p.obs_low(), p.n_obs()); },
          nb::rv_policy::move)
      .def_prop_ro(
          "obs_high", [](const Plant& p) { return copy_numpy(p.obs_high(), p.n_obs()); },
          nb::rv_policy::move)
      .def_prop_ro(
          "sensor_force", [](const Plant& p) { return copy_numpy(p.sensor_force(), 3); },
          nb::rv_policy::move)
      .def_prop_ro(
          "sensor_torque", [](const Plant& p) { return copy_numpy(p.sensor_torque(), 3); },
          nb::rv_policy::move)
      .def_prop_ro(
          "disturbance", [](const Plant& p) { return copy_numpy(p.disturbance(), 3); },
          nb::rv_policy::move)
      .def_prop_ro(
          "joint_positions",
          [](const Plant& p) {
            return vector_of(p.n_joints(), [&](double* o) { p.joint_positions(o); });
          },
          nb::rv_policy::move)
      .def_prop_ro(
          "joint_velocities",
          [](const Plant& p) {
            return vector_of(p.n_joints(), [&](double* o) { p.joint_velocities(o); });
          },
          nb::rv_policy::move)
      .def_prop_ro("active_joints",
                   [](const Plant& p) {
                     return std::vector<int>(p.active_joints(), p.active_joints() + p.n_act());
                   })
      .def_prop_ro("last_reward", &Plant::last_reward)
      .def_prop_ro("time", &Plant::time)
      .def_prop_ro("dt", &Plant::dt)
      .def_prop_ro("steps", &Plant::steps)
      .def_prop_ro("name", &Plant::name)
      .def(
          "scene_array",
          [](const Plant& p) {
            const Scene s = p.scene();
            return to_numpy(scene_rows(s), {s.size(), static_cast<std::size_t>(kSceneColumns)});
          },
          "Drawable primitives, one row each (SCENE_COLUMNS values): kind, pos[3], rot[9] "
          "(row-major), size[3], rgba[4].");
}

// The common interface of the plants.
void bind_plant_base(nb::module_& m) {
  PlantClass c(m, "Plant", "A simulated plant at a fixed control step (Y vertical).");
  def_plant_steps(c);
  def_plant_state(c);
}

// A plant (T::readouts(): a number, or an array of its values) and its parameters.
template <class T, class P>
void bind_plant(nb::module_& m, const char* name, const char* params_name) {
  bind_params<P>(m, params_name);
  nb::class_<T, Plant> c(m, name, T::kDoc);
  c.def(nb::init<const P&, std::uint64_t>(), "params"_a = P(), "seed"_a = 0)
      .def_prop_ro("params", &T::params);
  for (const sim::PlantReadout<T>& r : T::readouts()) {
    if (r.size == 1)
      c.def_prop_ro(r.name, [r](const T& t) {
        double v = 0.0;
        r.read(t, &v);
        return v;
      });
    else
      c.def_prop_ro(
          r.name, [r](const T& t) { return vector_of(r.size, [&](double* o) { r.read(t, o); }); },
          nb::rv_policy::move);
  }
}

}  // namespace

// Every plant of cpp/sim (sim/plants.inc, generated by the build from the headers that
// declare one), and their names (PLANTS: class, parameters, in the build's order).
void bind_plants(nb::module_& m) {
  bind_disturbance(m);
  bind_plant_base(m);
  nb::list names;
#define XCSRR_BIND_PLANT(T, P)           \
  bind_plant<sim::T, sim::P>(m, #T, #P); \
  names.append(nb::make_tuple(#T, #P));
  XCSRR_SIM_PLANTS(XCSRR_BIND_PLANT)
#undef XCSRR_BIND_PLANT
  m.attr("PLANTS") = nb::tuple(names);
}

}  // namespace xcsrr::bindings
