// Input limits of the parser, so that bad input fails with a clear error instead of a huge
// allocation. Tests lower them to check the logic without allocating hundreds of MiB.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "fixedlight/scenes/scene.h"

namespace fl::scenes::detail {

struct ParseLimits {
  std::size_t max_file_bytes = std::size_t{256} << 20;       // 256 MiB
  std::size_t max_array_elements = std::size_t{64} << 20;    // 64 Mi elements per array
  std::size_t max_total_array_bytes = std::size_t{512} << 20;  // all arrays together: one maximal GLdouble array
  // What a scene expands to, counted as the parser creates it: its calls (sizeof(Call) each) and
  // the frames a comparison keeps (kFrameBytesPerPixel), so that a small file of many statements
  // or buffer swaps is refused, not run out of memory.
  std::size_t max_scene_bytes = std::size_t{4} << 30;  // 4 GiB
};

// What one frame costs a comparison, per pixel, measured (compare --report of 500 128x128
// frames): the engine's framebuffer copy (16 bytes; 32 with the float colours a report shows)
// and the report's copy of it, the reference's colour and depth in the child, on the wire and in
// the parent (8 bytes each).
constexpr std::size_t kFrameBytesPerPixel = 80;

constexpr int kMaxWindowSize = 16384;

Scene parse_scene(std::string_view text, const std::string& path, const ParseLimits& limits);

}  // namespace fl::scenes::detail
