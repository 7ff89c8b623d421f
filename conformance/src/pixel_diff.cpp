// Pixel diffs: engine framebuffers (row 0 at the top) against OSMesa's (row 0 at the bottom).
#include "fixedlight/conformance/pixel_diff.h"

#include <algorithm>
#include <cstdlib>

#include "fixedlight/conformance/tolerance.h"

namespace fl::conformance {

bool PixelDiff::pass() const {
  return identical_share() >= kPixelIdenticalShare.value && max_lsb() <= kPixelMaxLsb.value &&
         depth_identical_share() >= kDepthIdenticalShare.value && max_depth_diff <= kDepthMaxSteps.value;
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
    if (e.width != r.width || e.height != r.height) {
      out.push_back(d);
      continue;
    }
    d.has_depth = e.has_depth && !r.depth.empty();
    int worst = -1;
    int64_t worst_dz = -1;
    for (int y = 0; y < r.height; ++y) {
      const int yd = r.height - 1 - y;  // the engine's row for GL row y
      for (int x = 0; x < r.width; ++x) {
        const std::size_t ei = e.index(x, yd), ri = static_cast<std::size_t>(y) * r.width + x;
        const uint8_t* ep = &e.rgba8[ei * 4];
        const uint8_t* rp = &r.rgba[ri * 4];
        ++d.pixels;
        int m = 0;
        for (int k = 0; k < 4; ++k) {
          const int dk = std::abs(int(ep[k]) - int(rp[k]));
          d.max_diff[k] = std::max(d.max_diff[k], dk);
          m = std::max(m, dk);
        }
        if (m == 0) ++d.identical;
        if (m <= 1) ++d.within_one;
        if (m > 0) {
          const bool engine_drew = e.writes[ei] > 0;
          const bool reference_drew = !std::equal(rp, rp + 4, &e.background[ei * 4]);
          if (engine_drew != reference_drew) ++d.coverage_mismatches;
        }
        if (m > worst) {
          worst = m;
          d.worst_x = x;
          d.worst_y = y;
          std::copy(ep, ep + 4, d.worst_engine);
          std::copy(rp, rp + 4, d.worst_reference);
        }
        if (d.has_depth) {
          const uint32_t ez = e.depth[ei], rz = r.depth[ri];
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
      }
    }
    out.push_back(d);
  }
  return out;
}

}  // namespace fl::conformance
