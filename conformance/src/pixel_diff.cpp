// Pixel diffs: engine framebuffers (row 0 at the top) against OSMesa's (row 0 at the bottom).
#include "fixedlight/conformance/pixel_diff.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "fixedlight/conformance/tolerance.h"
#include "fixedlight/raster/raster_constants.h"

namespace fl::conformance {

namespace {

// One pixel of both frames: the engine's at (x, y) in GL window coordinates, the reference's.
struct PixelPair {
  std::size_t engine_index, reference_index;  // into the engine's (y down) and the reference's (y up) buffers
  const uint8_t* engine;
  const uint8_t* reference;
  const uint8_t* engine_background;
  bool engine_drew;
  int max_lsb = 0;
  bool drawn_by_one_only() const {
    const bool reference_drew = !std::equal(reference, reference + 4, engine_background);
    return engine_drew != reference_drew;
  }
};

PixelPair pixel_pair(const raster::Framebuffer& e, const Frame& r, int x, int y) {
  const std::size_t ei = e.index(x, r.height - 1 - y), ri = static_cast<std::size_t>(y) * r.width + x;
  PixelPair p{ei, ri, &e.rgba8[ei * 4], &r.rgba[ri * 4], &e.background[ei * 4], e.writes[ei] > 0};
  for (int k = 0; k < 4; ++k) p.max_lsb = std::max(p.max_lsb, std::abs(int(p.engine[k]) - int(p.reference[k])));
  return p;
}

bool same_size(const raster::Framebuffer& e, const Frame& r) { return e.width == r.width && e.height == r.height; }

// fn(pair, x, y) for every pixel of two frames of the same size, in the reference's order
// (row 0 at the bottom), x and y in GL window coordinates.
template <class F>
void for_each_pixel_pair(const raster::Framebuffer& e, const Frame& r, F&& fn) {
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) fn(pixel_pair(e, r, x, y), x, y);
}

}  // namespace

bool PixelDiff::pass() const {
  if (!comparable()) return true;
  return identical_share() >= kPixelIdenticalShare.value && max_lsb() <= kPixelMaxLsb.value &&
         depth_identical_share() >= kDepthIdenticalShare.value && max_depth_diff <= kDepthMaxSteps.value;
}

std::string PixelDiff::verdict_line() const {
  if (!comparable()) return "not comparable: " + not_comparable;
  return fmt::format("{:.4f}% pixels identical, max {} LSB, depth {:.4f}% identical (max {} steps)",
                     100.0 * identical_share(), max_lsb(), 100.0 * depth_identical_share(), max_depth_diff);
}

std::vector<PixelDiff> diff_frames(const std::vector<raster::Framebuffer>& engine, const std::vector<Frame>& reference) {
  std::vector<PixelDiff> out;
  const std::size_t n = std::min(engine.size(), reference.size());
  for (std::size_t f = 0; f < n; ++f) {
    const raster::Framebuffer& e = engine[f];
    const Frame& r = reference[f];
    PixelDiff d;
    d.frame = static_cast<int>(f);
    d.width = r.width;
    d.height = r.height;
    if (!same_size(e, r)) {
      out.push_back(d);
      continue;
    }
    d.has_depth = e.has_depth && !r.depth.empty();
    int worst = -1;
    int64_t worst_dz = -1;
    for_each_pixel_pair(e, r, [&](const PixelPair& pp, int x, int y) {
      ++d.pixels;
      for (int k = 0; k < 4; ++k) d.max_diff[k] = std::max(d.max_diff[k], std::abs(int(pp.engine[k]) - int(pp.reference[k])));
      const int m = pp.max_lsb;
      if (m == 0) ++d.identical;
      if (m <= 1) ++d.within_one;
      if (m > 0 && pp.drawn_by_one_only()) ++d.coverage_mismatches;
      if (m > worst) {
        worst = m;
        d.worst_x = x;
        d.worst_y = y;
        std::copy(pp.engine, pp.engine + 4, d.worst_engine);
        std::copy(pp.reference, pp.reference + 4, d.worst_reference);
      }
      if (d.has_depth) {
        const uint32_t ez = e.depth[pp.engine_index], rz = r.depth[pp.reference_index];
        if (ez == rz) ++d.depth_identical;
        const int64_t dz = std::llabs(int64_t(ez) - int64_t(rz));
        d.max_depth_diff = std::max<uint32_t>(d.max_depth_diff, static_cast<uint32_t>(dz));
        if (dz > worst_dz) {
          worst_dz = dz;
          d.worst_depth_x = x;
          d.worst_depth_y = y;
          d.worst_depth_engine = ez;
          d.worst_depth_reference = rz;
        }
      }
    });
    out.push_back(d);
  }
  return out;
}

Rgba8Image difference_heatmap(const raster::Framebuffer& e, const Frame& r) {
  Rgba8Image img;
  if (!same_size(e, r)) return img;
  img.width = r.width;
  img.height = r.height;
  img.rgba.assign(r.rgba.size(), 255);
  for_each_pixel_pair(e, r, [&](const PixelPair& pp, int, int) {
    const bool depth_differs = e.has_depth && !r.depth.empty() && e.depth[pp.engine_index] != r.depth[pp.reference_index];
    uint8_t* out = &img.rgba[pp.reference_index * 4];
    if (pp.max_lsb == 0 && !depth_differs) {
      const int luma = (54 * pp.reference[0] + 183 * pp.reference[1] + 19 * pp.reference[2]) >> 8;
      out[0] = out[1] = out[2] = static_cast<uint8_t>(luma / 4);
    } else if (pp.max_lsb == 0) {
      out[0] = 0, out[1] = out[2] = 255;
    } else if (pp.drawn_by_one_only()) {
      out[0] = 255, out[1] = 0, out[2] = 255;
    } else if (pp.max_lsb == 1) {
      out[0] = out[1] = 255, out[2] = 0;
    } else {
      out[0] = static_cast<uint8_t>(std::min(255, 128 + 4 * pp.max_lsb)), out[1] = out[2] = 0;
    }
  });
  return img;
}

FloatImage signed_difference(const raster::Framebuffer& e, const Frame& r) {
  FloatImage img;
  if (!same_size(e, r)) return img;
  img.width = r.width;
  img.height = r.height;
  img.rgba.resize(r.rgba.size());
  const bool depth = e.has_depth && !r.depth.empty();
  if (depth) img.depth.resize(r.depth.size());
  for_each_pixel_pair(e, r, [&](const PixelPair& pp, int, int) {
    const std::size_t ri = pp.reference_index;
    for (int k = 0; k < 4; ++k) img.rgba[ri * 4 + k] = float(int(pp.engine[k]) - int(pp.reference[k])) / raster::kColorMax;
    if (depth) img.depth[ri] = float((double(e.depth[pp.engine_index]) - double(r.depth[ri])) / raster::kDepthMax);
  });
  return img;
}

}  // namespace fl::conformance
