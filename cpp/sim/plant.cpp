// SPDX-License-Identifier: MIT
#include "sim/plant.hpp"

#include <cmath>
#include <stdexcept>

namespace xcsrr::sim {

void check_finite(const double* v, int n, const char* what) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) throw std::invalid_argument(std::string(what) + " is not finite");
  }
}

}  // namespace xcsrr::sim
