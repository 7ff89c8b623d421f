// The feedback pipeline: clip -> cull -> two-sided colour -> flat shading (only with polygon
// modes) -> polygon mode -> tokens, as draw_pipe_validate.c orders Mesa's stages for feedback.
#include "fixedlight/raster/feedback.h"

#include <utility>

#include <GL/gl.h>

#include <algorithm>
#include <cmath>

#include "fixedlight/lighting/fp_env.h"
#include "fixedlight/raster/raster_constants.h"

namespace fl::raster {

namespace {

// The winding of a triangle as the stages after clipping see it. The float mode uses Mesa's
// determinant as it is. The spec mode computes it in double, which resolves areas the
// reference's float window coordinates cannot (freeglut's cone apex: two vertices equal in
// float, 1e-7 pixel apart in double) and misses areas rounding creates (the teapot's slivers).
// Below float resolution the winding is not a fact of the scene: the spec mode then decides as
// float window coordinates would, and says the decision is ambiguous so that the diff accepts
// either face's colour.
template <class T>
struct Winding {
  T det = 0;
  bool ambiguous = false;
};

template <Arithmetic A>
Winding<Scalar<A>> winding(const PostVertex<Scalar<A>>& a, const PostVertex<Scalar<A>>& b,
                           const PostVertex<Scalar<A>>& c) {
  using T = Scalar<A>;
  Winding<T> w{triangle_det(a, b, c), false};
  if constexpr (A == Arithmetic::Spec) {
    if (winding_below_float_resolution(a.window.x, a.window.y, b.window.x, b.window.y, c.window.x, c.window.y)) {
      // The float determinant of the float positions (draw_pipe_cull.c's arithmetic).
      const float fex = float(a.window.x) - float(c.window.x), fey = float(a.window.y) - float(c.window.y);
      const float ffx = float(b.window.x) - float(c.window.x), ffy = float(b.window.y) - float(c.window.y);
      w.det = T(fex * ffy - fey * ffx);
      w.ambiguous = true;
    }
  }
  return w;
}

}  // namespace

bool winding_below_float_resolution(double ax, double ay, double bx, double by, double cx, double cy) {
  const double ex = ax - cx, ey = ay - cy, fx = bx - cx, fy = by - cy;
  // Moving each vertex by delta (the resolution of float window coordinates here) changes the
  // determinant by at most about 2 delta (|ex| + |ey| + |fx| + |fy|).
  const double extent = std::max({std::fabs(ax), std::fabs(ay), std::fabs(bx), std::fabs(by), std::fabs(cx), std::fabs(cy)});
  const double delta = extent * kFloatWindowResolution;
  const double sensitivity = 2 * delta * (std::fabs(ex) + std::fabs(ey) + std::fabs(fx) + std::fabs(fy));
  return std::fabs(ex * fy - ey * fx) <= sensitivity;
}

template <Arithmetic A>
void FeedbackEmitter<A>::pass_through(float value) {
  FeedbackItem<T> item;
  item.token = FeedbackToken::PassThrough;
  item.pass_through = value;
  items_.push_back(item);
}

template <Arithmetic A>
void FeedbackEmitter<A>::emit_vertex(FeedbackItem<T>& item, const PostVertex<T>& v, const Vec4<T>* other) const {
  FeedbackVertex<T>& out = item.v[item.count++];
  // st_cb_feedback.c feedback_vertex: y = height - y for the top-down winsys buffer.
  out.window = {v.window.x, T(framebuffer_height_) - v.window.y, v.window.z};
  out.color = v.color[0];
  out.secondary = v.secondary[0];
  out.source = v.source;
  out.color_stale = v.color_stale;
  if (other) {
    out.face_ambiguous = true;
    out.other_face_color = *other;
  }
}

template <Arithmetic A>
void FeedbackEmitter<A>::draw(const ProcessedDraw<A>& d, DrawPath path) {
  const DenormalsAreZero fp_env(A == Arithmetic::Float);  // the draw pipeline runs under FTZ/DAZ
  const RasterState& r = d.raster;
  std::vector<PostVertex<T>> verts = post_vertices<A>(d, framebuffer_height_, /*clamp_colors=*/false, fused_viewport_);
  const auto vp = viewport_transform<A>(r, framebuffer_height_);
  const bool flat = r.shade_model == GL_FLAT;
  const std::array<uint32_t, 2> modes = pipe_polygon_modes(r);
  const bool unfilled = modes[0] != GL_FILL || modes[1] != GL_FILL;
  const bool front_ccw = r.front_face == GL_CCW;
  // The flat-shading stage only exists in the pipeline with a polygon mode (validate_pipeline).
  const bool flatshade_stage = unfilled && flat;

  uint32_t sliver = 0;  // the unfilled triangle being emitted is this sliver (0: none)
  bool triangle_begins = false;  // the next point or line is its triangle's first token
  auto point = [&](const PostVertex<T>& v, const Vec4<T>* other = nullptr) {
    FeedbackItem<T> item;
    item.token = FeedbackToken::Point;
    item.draw_index = d.draw_index;
    item.sliver = sliver;
    item.first_of_triangle = std::exchange(triangle_begins, false);
    emit_vertex(item, v, other);
    items_.push_back(item);
  };
  auto line = [&](const PostVertex<T>& a, const PostVertex<T>& b, const Vec4<T>* other_a = nullptr,
                  const Vec4<T>* other_b = nullptr) {
    FeedbackItem<T> item;
    item.token = reset_pending_ ? FeedbackToken::LineReset : FeedbackToken::Line;
    reset_pending_ = false;
    item.draw_index = d.draw_index;
    item.sliver = sliver;
    item.first_of_triangle = std::exchange(triangle_begins, false);
    emit_vertex(item, a, other_a);
    emit_vertex(item, b, other_b);
    items_.push_back(item);
  };

  // The draw module's segments: a streamed chunk's own, or the whole draw's.
  std::vector<Primitive> prims;
  const auto segments =
      d.segments.empty() ? split_draw(d.mode, static_cast<uint32_t>(verts.size()), path, false, d.elements_piece_limit)
                         : d.segments;
  for (const Segment& g : segments)
    for (Primitive p : decompose_segment(g)) {
      for (int k = 0; k < p.count; ++k) p.v[k] = g.vertex(p.v[k]);
      prims.push_back(p);
    }
  for (Primitive prim : prims) {
    if (prim.count == 1) {
      if (verts[prim.v[0]].clipmask == 0) point(verts[prim.v[0]]);
      continue;
    }
    if (prim.count == 2) {
      if (!clip_line<A>(verts, prim, vp, flat)) continue;
      PostVertex<T> a = verts[prim.v[0]], b = verts[prim.v[1]];
      if (flatshade_stage) {  // draw_pipe_flatshade.c: the provoking (last) vertex's colours
        a.color[0] = b.color[0];
        a.secondary[0] = b.secondary[0];
        a.color_stale = b.color_stale;
      }
      line(a, b);
      continue;
    }
    for (const Primitive& t : clip_triangle<A>(verts, prim, vp, flat)) {
      PostVertex<T> v[3] = {verts[t.v[0]], verts[t.v[1]], verts[t.v[2]]};
      const Winding<T> wind = winding<A>(v[0], v[1], v[2]);
      const T det = wind.det;
      // With two-sided lighting an ambiguous winding leaves either face's colour acceptable.
      Vec4<T> other[3];
      const bool alt = wind.ambiguous && r.two_side;
      if (alt) {
        const bool back = det * (front_ccw ? T(-1) : T(1)) < T(0);
        for (int k = 0; k < 3; ++k) other[k] = back ? v[k].color[0] : v[k].color[1];
      }
      if (r.cull) {
        // det < 0 winds counter-clockwise in GL's window frame; det == 0 counts as back.
        const bool front = det != T(0) && ((det < T(0)) == front_ccw);
        const bool culled = r.cull_face == GL_FRONT_AND_BACK ||
                            (r.cull_face == GL_FRONT && front) || (r.cull_face == GL_BACK && !front);
        if (culled) continue;
      }
      if (r.two_side && det * (front_ccw ? T(-1) : T(1)) < T(0)) {
        // draw_pipe_twoside.c: back faces take the back colours; zero area stays front.
        for (auto& x : v) {
          x.color[0] = x.color[1];
          x.secondary[0] = x.secondary[1];
        }
      }
      if (flatshade_stage) {
        for (int k = 0; k < 2; ++k) {
          v[k].color[0] = v[2].color[0];
          v[k].secondary[0] = v[2].secondary[0];
          v[k].color_stale = v[2].color_stale;
          other[k] = other[2];
        }
      }
      if (!unfilled) {
        FeedbackItem<T> item;
        item.token = FeedbackToken::Polygon;
        item.draw_index = d.draw_index;
        item.winding_ambiguous = wind.ambiguous;
        item.first_of_triangle = true;
        for (int k = 0; k < 3; ++k) emit_vertex(item, v[k], alt ? &other[k] : nullptr);
        items_.push_back(item);
        continue;
      }
      // draw_pipe_unfilled.c: the mode of the face the window-space winding says.
      const bool cw = det >= T(0);
      const uint32_t mode = (cw == front_ccw) ? modes[1] : modes[0];
      if (mode == GL_FILL) {
        FeedbackItem<T> item;
        item.token = FeedbackToken::Polygon;
        item.draw_index = d.draw_index;
        item.winding_ambiguous = wind.ambiguous;
        item.first_of_triangle = true;
        for (const auto& x : v) emit_vertex(item, x);
        items_.push_back(item);
        continue;
      }
      const bool below = wind.ambiguous || winding_below_float_resolution(double(v[0].window.x), double(v[0].window.y),
                                                                          double(v[1].window.x), double(v[1].window.y),
                                                                          double(v[2].window.x), double(v[2].window.y));
      sliver = below ? ++slivers_ : 0;
      triangle_begins = true;
      // The lines and points of an ambiguous winding, like its polygon, take either face's colour
      // (random seed 2698: the twoside stage and the unfilled stage read a zero float determinant
      // as different faces, front colours on the back face's points).
      const auto o = [&](int k) { return alt ? &other[k] : nullptr; };
      if (mode == GL_LINE) {
        if (t.flags & kResetStipple) reset_pending_ = true;
        if ((t.flags & kEdge2) && v[2].edgeflag) line(v[2], v[0], o(2), o(0));
        if ((t.flags & kEdge0) && v[0].edgeflag) line(v[0], v[1], o(0), o(1));
        if ((t.flags & kEdge1) && v[1].edgeflag) line(v[1], v[2], o(1), o(2));
      } else {
        if ((t.flags & kEdge0) && v[0].edgeflag) point(v[0], o(0));
        if ((t.flags & kEdge1) && v[1].edgeflag) point(v[1], o(1));
        if ((t.flags & kEdge2) && v[2].edgeflag) point(v[2], o(2));
      }
      sliver = 0;
      triangle_begins = false;
    }
  }
}

template class FeedbackEmitter<Arithmetic::Float>;
template class FeedbackEmitter<Arithmetic::Spec>;

}  // namespace fl::raster
