// SPDX-License-Identifier: MIT
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "common/scene.hpp"

namespace xcsrr::render {

// A pinhole camera: position, point looked at, up direction, vertical field of view.
// The defaults follow the plants' frame (Y vertical) and frame a human-scale torso.
struct Camera {
  double eye[3] = {2.0, 1.5, 2.6};
  double target[3] = {0.0, 0.7, 0.0};
  double up[3] = {0.0, 1.0, 0.0};
  double fovy_deg = 45.0;
  double znear = 0.05;
  double zfar = 100.0;
};

// A square grid of lines on the plane {x[up_axis] = height}, centred on the origin.
struct Ground {
  bool visible = true;
  int up_axis = 1;  // 0 = x, 1 = y, 2 = z
  double height = 0.0;
  double half_extent = 2.0;
  double spacing = 0.25;
  float rgb[3] = {0.45f, 0.47f, 0.52f};
};

// What is drawn besides the primitives.
struct RenderOptions {
  float background[3] = {0.93f, 0.94f, 0.96f};
  Ground ground;
};

// An RGB image, 3 bytes a pixel, rows top first.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

// Largest accepted image side, in pixels.
inline constexpr int kMaxImageSide = 8192;

// Throws std::invalid_argument for non-finite or out-of-range values.
void validate(const Scene& scene);
void validate(const Camera& camera);
void validate(const RenderOptions& options);

// Headless software renderer on its own OSMesa context (GL 1.x fixed function).
// Thread safety: every frame of every Renderer in the process is drawn under one
// process-wide mutex, the context is current only while a frame is drawn and no
// context is left current on the calling thread afterwards, so Renderers may be
// created, used and destroyed from any thread; frames are serialised, not parallel.
class Renderer {
 public:
  // Throws std::invalid_argument for a size outside [1, kMaxImageSide] and
  // std::runtime_error when OSMesa cannot create the context.
  Renderer(int width = 640, int height = 480);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const;
  int height() const;
  // Background and ground; set_options validates (std::invalid_argument) and may be
  // called while another thread renders.
  RenderOptions options() const;
  void set_options(const RenderOptions& options);

  // Draws the scene; the result has rows top first.
  Image render(const Scene& scene, const Camera& camera);
  // Same, writing width * height * 3 bytes to out.
  void render_into(const Scene& scene, const Camera& camera, std::uint8_t* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace xcsrr::render
