// The rasterizer: processed draws in, a framebuffer out, following the rules of
// raster_constants.h and the order of Mesa's llvmpipe render path (which draws go through the
// draw module's clipper, how quads split, triangle/line/point setup, attribute planes sampled
// at pixel centres, perspective-correct colour, depth test, colour sum, unorm8 conversion).
#pragma once

#include <cstdint>
#include <vector>

#include "fixedlight/raster/draw_pipeline.h"
#include "fixedlight/raster/draw_split.h"
#include "fixedlight/raster/machine.h"

namespace fl::raster {

// The framebuffer, stored as the draw module sees it: row 0 at the TOP (y down).
struct Framebuffer {
  int width = 0, height = 0;
  bool has_depth = false;
  std::vector<uint8_t> rgba8;      // width * height * 4
  std::vector<float> rgba_float;   // the colour each pixel was last written with, before quantisation
                                   // (empty when not kept: see float_colors)
  std::vector<uint32_t> depth;     // 24-bit values, when has_depth
  std::vector<uint32_t> writes;    // fragments written per pixel since the last colour clear
  std::vector<uint8_t> background; // the RGBA8 value the last colour clear left (zero at first)
  Framebuffer() = default;
  // `float_colors`: keep rgba_float (what OpenEXR output shows); without it a fragment writes a
  // third of the bytes, and nothing the RGBA8, depth and write counts hold changes.
  Framebuffer(int w, int h, bool depth_buffer, bool float_colors = true);
  // What one framebuffer of this size holds, before allocating it.
  static constexpr std::size_t kBytesPerPixel = 4 + 4 * sizeof(float) + 2 * sizeof(uint32_t) + 4;
  static std::size_t bytes_for(int w, int h) { return std::size_t(w) * std::size_t(h) * kBytesPerPixel; }
  std::size_t index(int x, int y_down) const { return static_cast<std::size_t>(y_down) * width + x; }
};


template <Arithmetic A>
class Rasterizer {
 public:
  using T = Scalar<A>;
  Rasterizer(int width, int height, bool depth_buffer, bool float_colors = true);

  // lighting::Variation bits the rasterizer reproduces (kLlvmpipeNineVertexTriangles); 0 normally.
  void set_variations(uint32_t v) { variations_ = v; }

  void clear(const ClearRequest& request, const RasterState& state);
  void draw(const ProcessedDraw<A>& d, DrawPath path);

  const Framebuffer& framebuffer() const { return fb_; }

 private:
  struct SetupVertex;  // window position and the colours setup reads
  void draw_segment(const ProcessedDraw<A>& d, const Segment& g, std::vector<PostVertex<T>>& verts);
  void triangle(const RasterState& r, const PostVertex<T>& a, const PostVertex<T>& b, const PostVertex<T>& c);
  void line(const RasterState& r, const PostVertex<T>& a, const PostVertex<T>& b);
  void point(const RasterState& r, const PostVertex<T>& v);
  void fragment(const RasterState& r, int x, int y_down, T z, const Vec4<T>& primary, const Vec4<T>& secondary);
  // Shades every pixel of [x0, x1] x [y0, y1] (y down) inside the edge functions (triangles,
  // lines); the types live in rasterizer.cpp.
  template <class EdgeFunctions, class FragmentShading>
  void shade(const RasterState& r, const EdgeFunctions& edges, const FragmentShading& s, int x0, int x1, int y0,
             int y1);
  // The pixel loop itself, inlined into shade() and into shade_fma(), its copy compiled for
  // CPUs with FMA (so that the planes' fused multiply-adds are instructions, not libm calls).
  template <class EdgeFunctions, class FragmentShading>
  void shade_rows(const RasterState& r, const EdgeFunctions& edges, const FragmentShading& s, int x0, int x1,
                  int y0, int y1);
  template <class EdgeFunctions, class FragmentShading>
  void shade_fma(const RasterState& r, const EdgeFunctions& edges, const FragmentShading& s, int x0, int x1,
                 int y0, int y1);

  Framebuffer fb_;
  bool fma_;
  std::vector<PostVertex<T>> post_;  // the current draw's vertices, kept from draw to draw
  uint32_t variations_ = 0;
};

}  // namespace fl::raster
