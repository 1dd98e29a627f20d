// Draws a frame's particles headless: each particle a disc (2D, flat colour) or a shaded sphere (3D) splatted into
// a depth buffer through a pinhole or orthographic camera, coloured by one quantity through a viridis-like map,
// with a colour bar and the time. No X server, no GPU.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "frame_reader.hpp"
#include "image.hpp"

namespace usph::render {

struct Camera {
  bool orthographic = true;
  std::array<double, 3> eye{}, right{}, up{}, forward{};  // orthonormal basis; forward looks into the scene
  double focal = 1.0;   // perspective: pixels per unit of (lateral / depth)
  double scale = 1.0;   // orthographic: pixels per metre
  double cx = 0.0, cy = 0.0;  // image position of the optical axis, pixels
  // Pixel position and depth of a world point; depth <= 0 is behind a perspective camera.
  std::array<double, 3> project(const std::array<double, 3>& p) const;
  // Pixels per metre at a depth.
  double pixels_per_metre(double depth) const { return orthographic ? scale : focal / depth; }
};

struct Bounds {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
};

// The camera that frames `b` in a w x h image's plot area (left `plot_width` pixels): 2D looks down -z at the
// x-y plane; 3D looks at the centre along the thinner horizontal axis, turned 25 degrees and raised 25 degrees,
// `up` being the scene's up direction.
Camera fit_camera(int dimensions, const Bounds& b, int plot_width, int height, const std::array<double, 3>& up);
// A camera from the scene's `render: {camera: ...}` (projection, position, target, up, fov in degrees, height).
Camera scene_camera(bool orthographic, const std::array<double, 3>& position, const std::array<double, 3>& target,
                    const std::array<double, 3>& up, double fov_degrees, double view_height, int plot_width, int height);

// The colour of value fraction u in [0, 1] (viridis-like, 256 levels).
Rgb colormap(double u);
extern const Rgb background, boundary_grey, text_colour;

struct SplatOptions {
  int width = 960, height = 540;
  double radius = 0.75;          // particle radius, in spacings: 0.75 covers a lattice seen face-on (needs 1/sqrt(2))
  double spacing = 0.02;         // m
  int dimensions = 3;
  bool show_boundary = true;
  // 3D cutaway: a boundary particle is drawn only where its wall faces away from the camera (the floor seen from
  // above, the far walls), its wall told by the largest scaled offset from the centre of `walls`.
  bool cutaway = false;
  Bounds walls;
  std::vector<uint8_t> set_is_boundary;  // by set_index
  std::vector<uint8_t> set_hidden;       // by set_index: not drawn
  std::string quantity_label;    // colour bar title, e.g. "velocity m/s"
  double lo = 0.0, hi = 1.0;     // colour range
  double time = 0.0;
};

// The per-particle scalar the colour comes from: "velocity" (magnitude), "density", "temperature",
// "weight:BEHAVIOR"; std::nullopt when the frame has no such array.
std::optional<std::vector<double>> colour_values(const Frame& f, const std::string& quantity);

// Width of the plot area left of the colour bar for an image `width` wide.
int plot_width(int width);

Image splat(const Frame& f, const std::vector<double>& values, const Camera& cam, const SplatOptions& o);

}  // namespace usph::render
