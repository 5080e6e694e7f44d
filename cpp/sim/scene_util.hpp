// SPDX-License-Identifier: MIT
#pragma once
#include "common/scene.hpp"

namespace xcsrr::sim {

// Primitive builders. R: ODE 3x4 rotation (row-major, 4th column ignored) or nullptr.
Primitive make_box(const double* pos, const double* R, double lx, double ly, double lz,
                   const float* rgba);
Primitive make_sphere(const double* pos, double radius, const float* rgba);
// A cylinder centred at (x, y, z) along world axis `axis` (0, 1, 2).
Primitive make_cylinder(double x, double y, double z, int axis, double radius, double length,
                        const float* rgba);
// An arrow from tail along (dx, dy, dz).
Primitive make_arrow(const double* tail, double dx, double dy, double dz, const float* rgba);

}  // namespace xcsrr::sim
