// SPDX-License-Identifier: MIT
#include <nanobind/stl/map.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include "bindings.hpp"
#include "params_convert.hpp"

namespace nb = nanobind;

namespace xcsrr::bindings {

Params params_from_map(const std::map<std::string, double>& values) {
  Params p;
  for (const auto& [name, v] : values) set_param(p, name, v);
  p.validate();
  return p;
}

std::map<std::string, double> params_to_map(const Params& p) {
  std::map<std::string, double> out;
  for (const auto& s : param_specs()) out[s.name] = get_param(p, s.name);
  return out;
}

void bind_params(nb::module_& m) {
  // Each parameter: name, kind, doc, choices and its range (kind, lo, hi; Range::Kind's
  // names in snake case, "any" for bools and choices).
  m.def("param_specs", [] {
    using R = std::tuple<std::string, double, double>;
    std::vector<std::tuple<std::string, std::string, std::string, std::vector<std::string>, R>> out;
    static const char* kinds[] = {"int", "real", "bool", "choice"};
    static const char* ranges[] = {"any",          "closed", "open_closed", "positive",
                                   "non_negative", "ints",   "levels",      "magnitude"};
    for (const auto& s : param_specs())
      out.emplace_back(s.name, kinds[static_cast<int>(s.kind)], s.doc, s.choices,
                       R{ranges[static_cast<int>(s.range.kind)], s.range.lo, s.range.hi});
    return out;
  });
  m.def("param_defaults", [] { return params_to_map(Params{}); });
  m.def("param_table1", [] { return params_to_map(table1_params()); });
  m.def(
      "validate_params",
      [](const std::map<std::string, double>& values) {
        return params_to_map(params_from_map(values));
      },
      nb::arg("values"));
}

}  // namespace xcsrr::bindings
