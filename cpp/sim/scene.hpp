// SPDX-License-Identifier: MIT
#pragma once
#include <vector>

namespace xcsrr::sim {

// One drawable primitive of a plant's state, in world coordinates (metres).
// Box: size = full edge lengths (x, y, z) in the body frame.
// Sphere: size[0] = radius.
// Cylinder: size[0] = radius, size[1] = length, along the body frame's z axis,
//   centred on pos.
// Arrow: pos = tail, size = vector from tail to head (world frame; rot unused).
// rot is the body-to-world rotation, row-major.
struct Primitive {
  enum Kind { Box, Sphere, Cylinder, Arrow } kind;
  double pos[3];
  double rot[9];
  double size[3];
  float rgba[4];
};

using Scene = std::vector<Primitive>;

}  // namespace xcsrr::sim
