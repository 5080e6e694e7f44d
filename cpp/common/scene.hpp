// SPDX-License-Identifier: MIT
// The plant-to-renderer contract: drawable primitives of a plant's state and their row
// layout on the wire (one row of kSceneColumns doubles per primitive).
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace xcsrr {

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

// Width of a scene row: kind, pos[3], rot[9] (row-major), size[3], rgba[4].
inline constexpr int kSceneColumns = 1 + 3 + 9 + 3 + 4;

// The scene as rows of kSceneColumns values (scene.size() x kSceneColumns, row-major).
inline std::vector<double> scene_rows(const Scene& scene) {
  std::vector<double> v;
  v.reserve(scene.size() * kSceneColumns);
  for (const auto& q : scene) {
    v.push_back(static_cast<double>(q.kind));
    v.insert(v.end(), q.pos, q.pos + 3);
    v.insert(v.end(), q.rot, q.rot + 9);
    v.insert(v.end(), q.size, q.size + 3);
    for (float c : q.rgba) v.push_back(static_cast<double>(c));
  }
  return v;
}

// A scene of n primitives from parallel arrays: kind (n), pos (n x 3), rot (n x 9,
// row-major), size (n x 3), rgba (n x 4). Throws std::invalid_argument for an unknown kind.
inline Scene scene_from_arrays(std::size_t n, const std::int32_t* kind, const double* pos,
                               const double* rot, const double* size, const float* rgba) {
  Scene scene(n);
  for (std::size_t i = 0; i < n; ++i) {
    Primitive& p = scene[i];
    const std::int32_t k = kind[i];
    if (k < Primitive::Box || k > Primitive::Arrow) {
      throw std::invalid_argument("kind " + std::to_string(k) + " of primitive " +
                                  std::to_string(i) +
                                  " is not 0 (box), 1 (sphere), 2 (cylinder) or 3 (arrow)");
    }
    p.kind = static_cast<Primitive::Kind>(k);
    for (int j = 0; j < 3; ++j) p.pos[j] = pos[3 * i + j];
    for (int j = 0; j < 9; ++j) p.rot[j] = rot[9 * i + j];
    for (int j = 0; j < 3; ++j) p.size[j] = size[3 * i + j];
    for (int j = 0; j < 4; ++j) p.rgba[j] = rgba[4 * i + j];
  }
  return scene;
}

}  // namespace xcsrr
