// An 8-bit RGB image with the little drawing a preview needs (rectangles, 5x7 bitmap text) and PNG files (libpng).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace usph::render {

using Rgb = std::array<uint8_t, 3>;

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row-major from the top, 3 bytes per pixel

  Image() = default;
  Image(int w, int h, Rgb fill);
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);  // ignores pixels outside the image
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);  // [x0, x1) x [y0, y1), clipped
  // Text in the built-in 5x7 font (digits, lower-case letters, K, and . , - + = : / ^ ( ) _ space; other
  // characters draw as a box), each glyph scale x (5 x 7) pixels with one scaled column between; returns its width.
  int draw_text(int x, int y, const std::string& text, Rgb c, int scale = 1);
  static int text_width(const std::string& text, int scale = 1) { return int(text.size()) * 6 * scale; }
};

// The image as PNG bytes; throws std::runtime_error on a libpng error.
std::string png_bytes(const Image& img);
// Written to a temporary name in the same folder and renamed into place.
void write_png(const Image& img, const std::filesystem::path& file);
// Reads an 8-bit RGB or RGBA PNG (alpha dropped); throws std::runtime_error naming the file.
Image read_png(const std::filesystem::path& file);

}  // namespace usph::render
