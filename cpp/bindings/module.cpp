// SPDX-License-Identifier: MIT
#include "bindings.hpp"

NB_MODULE(_core, m) {
  m.doc() = "xcsrr compiled core (private; use the xcsrr package)";
#ifdef XCSRR_WITH_SIM
  m.attr("with_sim") = true;
#else
  m.attr("with_sim") = false;
#endif
  xcsrr::bindings::bind_params(m);
  xcsrr::bindings::bind_cluster(m);
  xcsrr::bindings::bind_agent(m);
#ifdef XCSRR_WITH_SIM
  xcsrr::bindings::bind_sim(m);
#endif
}
