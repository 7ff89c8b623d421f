// The pixel-by-pixel diff of every frame: colour and depth, engine against the reference.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fixedlight/conformance/image_io.h"
#include "fixedlight/conformance/reference.h"
#include "fixedlight/raster/rasterizer.h"

namespace fl::conformance {

struct PixelDiff {
  int frame = 0;
  int width = 0, height = 0;
  uint64_t pixels = 0;               // compared
  uint64_t identical = 0;            // all four channels equal
  uint64_t within_one = 0;           // every channel within 1 LSB (identical ones included)
  int max_diff[4] = {0, 0, 0, 0};    // per channel, LSB
  // Differing pixels drawn by one backend only. The engine counts its fragments; the reference
  // is taken to have drawn a pixel when it differs from the colour of the last clear.
  uint64_t coverage_mismatches = 0;
  // The worst pixel (largest channel difference), in GL window coordinates (y up).
  int worst_x = -1, worst_y = -1;
  uint8_t worst_engine[4] = {0, 0, 0, 0}, worst_reference[4] = {0, 0, 0, 0};
  // Depth (when both have a depth buffer).
  bool has_depth = false;
  uint64_t depth_identical = 0;
  uint32_t max_depth_diff = 0;
  int worst_depth_x = -1, worst_depth_y = -1;
  uint32_t worst_depth_engine = 0, worst_depth_reference = 0;
  // Non-empty when the frame drew with state fixedlight does not model ("uses GL_TEXTURE_2D"):
  // its figures are kept for the report, but they are not held to the bounds.
  std::string not_comparable;

  double identical_share() const { return pixels ? double(identical) / double(pixels) : 1.0; }
  double within_one_share() const { return pixels ? double(within_one) / double(pixels) : 1.0; }
  double coverage_share() const { return pixels ? double(coverage_mismatches) / double(pixels) : 0.0; }
  double depth_identical_share() const { return (has_depth && pixels) ? double(depth_identical) / double(pixels) : 1.0; }
  int max_lsb() const { return std::max(std::max(max_diff[0], max_diff[1]), std::max(max_diff[2], max_diff[3])); }
  bool pass() const;  // within the bounds; true for a frame that is not comparable
  bool comparable() const { return not_comparable.empty(); }
  // One line for a verdict: "99.9800% pixels identical, max 1 LSB, depth 100.0000% identical (max 0 steps)",
  // or "not comparable: uses GL_TEXTURE_2D".
  std::string verdict_line() const;
};

// Frame by frame; a differing frame count is reported by the caller.
std::vector<PixelDiff> diff_frames(const std::vector<raster::Framebuffer>& engine, const std::vector<Frame>& reference);

// What one pixel's difference is, worst first as the heatmap shows it.
enum class PixelClass : uint8_t {
  Identical,         // colour and depth equal
  DepthOnly,         // colour equal, depth differs
  WithinOneLsb,      // every channel within 1 LSB
  Beyond,            // some channel off by 2 LSB or more
  CoverageMismatch,  // drawn by one backend only
};

// The heatmap of a frame (row 0 at the bottom): identical pixels as a dim grey copy of the
// reference's luminance, depth-only differences cyan, 1 LSB yellow, more red (brighter for larger
// differences), coverage mismatches magenta. Frames of different sizes give an empty image.
Rgba8Image difference_heatmap(const raster::Framebuffer& engine, const Frame& reference);

// The signed difference engine - reference per pixel, in float: RGBA in units of 1/255 of full
// scale (so +-1 LSB is +-1/255) and Z in units of the full depth range.
FloatImage signed_difference(const raster::Framebuffer& engine, const Frame& reference);

}  // namespace fl::conformance
