// SPDX-License-Identifier: MIT
// The renderer's own extension module (xcsrr._render), loaded on first use so that the
// learner imports without OSMesa.
#include "bindings/bindings.hpp"

NB_MODULE(_render, m) {
  m.doc() = "xcsrr headless OSMesa renderer (private; use xcsrr.render)";
  xcsrr::bindings::bind_render(m);
}
