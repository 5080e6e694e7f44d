// SPDX-License-Identifier: MIT
#include "bindings/bindings.hpp"
#include "common/scene.hpp"
#ifdef XCSRR_WITH_SIM
#include "sim/plant.hpp"
#endif

NB_MODULE(_core, m) {
  m.doc() = "xcsrr compiled core (private; use the xcsrr package)";
#ifdef XCSRR_WITH_SIM
  m.attr("with_sim") = true;
#else
  m.attr("with_sim") = false;
#endif
#ifdef XCSRR_WITH_RENDER
  m.attr("with_render") = true;
#else
  m.attr("with_render") = false;
#endif
  // Wire formats: values of a scene row (Plant.scene_array, render.scene_arrays) and the
  // values Plant.step_into writes after the observation.
  m.attr("SCENE_COLUMNS") = xcsrr::kSceneColumns;
#ifdef XCSRR_WITH_SIM
  m.attr("STEP_INFO_SIZE") = xcsrr::sim::kStepInfoSize;
#endif
  xcsrr::bindings::bind_params(m);
  xcsrr::bindings::bind_cluster(m);
  xcsrr::bindings::bind_agent(m);
#ifdef XCSRR_WITH_SIM
  xcsrr::bindings::bind_plants(m);
  xcsrr::bindings::bind_loop(m);
#endif
}
