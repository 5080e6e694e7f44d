// SPDX-License-Identifier: MIT
#pragma once
#include <variant>
#include <vector>

#include "sim/disturbance.hpp"

// What the bindings read to expose a plant without naming it: its parameters as a name ->
// field table and the values it reports beyond the Plant interface. A plant's header
// declares itself with XCSRR_PLANT(Class, Params) on a line of its own (the build lists
// the headers that do, cpp/sim/CMakeLists.txt); the class then provides
//   static constexpr const char* kDoc;           its one-line description
//   static const std::vector<PlantReadout<Class>>& readouts();
//   const Params& params() const;  and a constructor (const Params&, std::uint64_t seed),
// and Params provides
//   static constexpr const char* kDoc;
//   static const std::vector<ParamField<Params>>& fields();   every field, in order,
// with check_params(const Params&) beside it (std::invalid_argument naming the field).
#define XCSRR_PLANT(Class, Params)
// An entry of a parameter table, the field named once (P: the parameters' type in scope):
// XCSRR_FIELD(dt) is {"dt", &P::dt}.
#define XCSRR_FIELD(name) \
  { #name, &P::name }

namespace xcsrr::sim {

// One field of a parameter table: its name and where it sits in P.
template <class P>
struct ParamField {
  const char* name;
  std::variant<double P::*, int P::*, bool P::*, DisturbanceParams P::*> member;
};

// A value a plant reports beyond the Plant interface (the rig's motor current, ...): its
// name, its number of values (1: a number) and how to read it.
template <class T>
struct PlantReadout {
  const char* name;
  int size;
  void (*read)(const T& plant, double* out);
};

}  // namespace xcsrr::sim
