// The primitive pipeline between vertex processing and rasterization or feedback: window
// coordinates, primitive decomposition, clipping against the view volume, culling, two-sided
// colour selection, flat shading and polygon modes.
//
// Each stage follows GL 2.1 (sections 2.11-2.14 and 3.5) and, in the float mode, the exact order
// of Mesa's gallium draw module (draw_pt_post_vs.c, draw_decompose_tmp.h, draw_pipe_clip.c,
// draw_pipe_cull.c, draw_pipe_twoside.c, draw_pipe_flatshade.c, draw_pipe_unfilled.c) as OSMesa
// runs it with DRAW_USE_LLVM=0.
#pragma once

#include <cstdint>
#include <vector>

#include "fixedlight/raster/draw_split.h"
#include "fixedlight/raster/machine.h"

namespace fl::raster {

// Edge and stipple-reset bits of a decomposed triangle (draw_pipe.h DRAW_PIPE_*).
constexpr uint16_t kEdge0 = 0x1;  // edge v0 -> v1
constexpr uint16_t kEdge1 = 0x2;  // edge v1 -> v2
constexpr uint16_t kEdge2 = 0x4;  // edge v2 -> v0
constexpr uint16_t kEdgeAll = 0x7;
constexpr uint16_t kResetStipple = 0x8;

// A vertex after vertex processing, in the draw module's window frame: x right, y DOWN from the
// top of the framebuffer (OSMesa's buffer is a y-flipped winsys buffer), z in [near, far].
template <class T>
struct PostVertex {
  Vec4<T> clip{};
  Vec4<T> window{};          // x, y_down, z, 1/w; valid when clipmask == 0 or made by clipping
  Vec4<T> color[2]{};        // primary colour for the front (0) and back (1) face
  Vec4<T> secondary[2]{};
  uint32_t clipmask = 0;     // bit i: outside plane i (x<=w, x>=-w, y<=w, y>=-w, z>=-w, z<=w)
  bool edgeflag = true;
  bool color_stale = false;  // made by clipping under flat shading: the reference leaves it stale
  int64_t source = -1;       // stream index of the original vertex; -1 when made by clipping
};

// A decomposed primitive: 1, 2 or 3 vertex indices into a vertex list.
struct Primitive {
  uint8_t count = 0;  // 1 point, 2 line, 3 triangle
  uint16_t flags = 0;
  uint32_t v[3] = {0, 0, 0};
};

// The viewport transform as the draw module holds it (scale and translate per axis).
template <class T>
struct ViewportTransform {
  Vec3<T> scale{}, translate{};
  T framebuffer_height = 0;
};
template <Arithmetic A>
ViewportTransform<Scalar<A>> viewport_transform(const RasterState& r, int framebuffer_height);

// Clip coordinates to the window frame: oow = 1/w; x*oow*scale + translate, unfused (the C code
// of the draw module, and vertices made by clipping) or fused (llvmpipe's JIT on an FMA CPU).
template <class T>
Vec4<T> window_from_clip(const Vec4<T>& clip, const ViewportTransform<T>& vp, bool fused = false);

// Builds the post-vertex list of a draw. `clamp_colors` applies GL's vertex colour clamp (the
// rendering default); the feedback pass runs unclamped (glClampColor(GL_CLAMP_VERTEX_COLOR, FALSE)).
// `fused_viewport` gives the original vertices llvmpipe's fused viewport multiply-add.
template <Arithmetic A>
std::vector<PostVertex<Scalar<A>>> post_vertices(const ProcessedDraw<A>& d, int framebuffer_height,
                                                 bool clamp_colors, bool fused_viewport = false);
// The same into `out`, resized to the draw and every field rewritten: a caller that keeps `out`
// from draw to draw allocates and initialises it once, not per draw.
template <Arithmetic A>
void post_vertices_into(const ProcessedDraw<A>& d, int framebuffer_height, bool clamp_colors, bool fused_viewport,
                        std::vector<PostVertex<Scalar<A>>>& out);

// Splits a GL primitive of `count` vertices into points, lines and triangles in the order and
// with the vertex order Mesa's decomposition uses with the last-vertex provoking convention.
std::vector<Primitive> decompose(uint32_t mode, uint32_t count);

// A segment's primitives (draw_split.h), indexed 0..s.vertices() (map them with s.vertex()), with
// draw_decompose_tmp.h's split flags: a line strip continuing an earlier piece keeps its stipple
// running, and a polygon piece has no edge along a split (its spoke after an earlier piece, its
// closing edge before a later one), so the pieces together decompose as the whole draw does.
// A piece left a line loop (split_draw's indexed_loop_pieces) closes only when `setup_closes_loops`
// (llvmpipe's setup, which always closes a loop); the pipeline closes a loop only when unsplit.
std::vector<Primitive> decompose_segment(const Segment& s, bool setup_closes_loops = false);

// Sutherland-Hodgman clipping of one triangle against the planes in `clipmask` (draw_pipe_clip.c
// do_clip_tri): appends new vertices to `verts` and returns the emitted triangles (a fan with the
// first surviving vertex last).
template <Arithmetic A>
std::vector<Primitive> clip_triangle(std::vector<PostVertex<Scalar<A>>>& verts, const Primitive& tri,
                                     const ViewportTransform<Scalar<A>>& vp, bool flat);
// Clips a line (do_clip_line); returns false when it is entirely outside.
template <Arithmetic A>
bool clip_line(std::vector<PostVertex<Scalar<A>>>& verts, Primitive& line,
               const ViewportTransform<Scalar<A>>& vp, bool flat);

// The signed area of a triangle in the window frame, (v0-v2) x (v1-v2): negative when it winds
// counter-clockwise in GL's (y up) window coordinates.
template <class T>
T triangle_det(const PostVertex<T>& a, const PostVertex<T>& b, const PostVertex<T>& c);

}  // namespace fl::raster
