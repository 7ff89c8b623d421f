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
};

constexpr int kMaxWindowSize = 16384;

Scene parse_scene(std::string_view text, const std::string& path, const ParseLimits& limits);

}  // namespace fl::scenes::detail
