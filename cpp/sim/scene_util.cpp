// SPDX-License-Identifier: MIT
#include "sim/scene_util.hpp"

namespace xcsrr::sim {

namespace {

Primitive blank(Primitive::Kind kind, const float* rgba) {
  Primitive p{};
  p.kind = kind;
  const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) p.rot[i] = I[i];
  for (int i = 0; i < 4; ++i) p.rgba[i] = rgba[i];
  return p;
}

}  // namespace

Primitive make_box(const double* pos, const double* R, double lx, double ly, double lz,
                   const float* rgba) {
  Primitive p = blank(Primitive::Box, rgba);
  for (int i = 0; i < 3; ++i) p.pos[i] = pos[i];
  if (R) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p.rot[3 * r + c] = R[4 * r + c];
  }
  p.size[0] = lx, p.size[1] = ly, p.size[2] = lz;
  return p;
}

Primitive make_sphere(const double* pos, double radius, const float* rgba) {
  Primitive p = blank(Primitive::Sphere, rgba);
  for (int i = 0; i < 3; ++i) p.pos[i] = pos[i];
  p.size[0] = radius;
  return p;
}

Primitive make_cylinder(double x, double y, double z, int axis, double radius, double length,
                        const float* rgba) {
  Primitive p = blank(Primitive::Cylinder, rgba);
  p.pos[0] = x, p.pos[1] = y, p.pos[2] = z;
  // Body z maps to the world axis (columns of rot are the body axes in world).
  if (axis == 0) {
    const double R[9] = {0, 0, 1, 0, 1, 0, -1, 0, 0};
    for (int i = 0; i < 9; ++i) p.rot[i] = R[i];
  } else if (axis == 1) {
    const double R[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0};
    for (int i = 0; i < 9; ++i) p.rot[i] = R[i];
  }
  p.size[0] = radius, p.size[1] = length;
  return p;
}

Primitive make_arrow(const double* tail, double dx, double dy, double dz, const float* rgba) {
  Primitive p = blank(Primitive::Arrow, rgba);
  for (int i = 0; i < 3; ++i) p.pos[i] = tail[i];
  p.size[0] = dx, p.size[1] = dy, p.size[2] = dz;
  return p;
}

}  // namespace xcsrr::sim
