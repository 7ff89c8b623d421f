// The raster stages' thresholds for spreading work over threads (fl::parallel_for, in
// lighting/parallel.h): per-vertex stages of large draws and the rows of large primitives.
#pragma once

#include <cstddef>

#include "fixedlight/lighting/parallel.h"

namespace fl::raster {

// Below twice this many vertices a stage stays on one thread (starting threads costs more).
constexpr std::size_t kVerticesPerThread = 32768;

// Below twice this many pixels a triangle's rows stay on one thread.
constexpr std::size_t kPixelsPerThread = 65536;

using fl::parallel_for;

}  // namespace fl::raster
