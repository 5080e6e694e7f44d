// SPDX-License-Identifier: MIT
#include "bindings.hpp"

namespace xcsrr::bindings {

void bind_params(nanobind::module_& m) { (void)m; }

}  // namespace xcsrr::bindings
