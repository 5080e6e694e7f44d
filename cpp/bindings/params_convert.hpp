// SPDX-License-Identifier: MIT
#pragma once
#include <map>
#include <string>

#include "xcsrr/params.hpp"

namespace xcsrr::bindings {

// Parameters travel between Python and C++ as {name: value}; choices as their index.
Params params_from_map(const std::map<std::string, double>& values);  // validates
std::map<std::string, double> params_to_map(const Params& p);

}  // namespace xcsrr::bindings
