// Triangles, lines and points to pixels, as llvmpipe (Mesa 22.3) sets them up and shades them
// for an OSMesa RGBA buffer. raster_constants.h states the rules; the comments at each step name
// the Mesa function it follows.
#include "fixedlight/raster/rasterizer.h"
#include "fixedlight/raster/parallel.h"

#include <GL/gl.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "fixedlight/lighting/fp_env.h"
#include "fixedlight/raster/raster_constants.h"

namespace fl::raster {

bool reference_uses_fma() { return cpu_has_fma(); }

Framebuffer::Framebuffer(int w, int h, bool depth_buffer, bool float_colors)
    : width(w),
      height(h),
      has_depth(depth_buffer),
      rgba8(static_cast<std::size_t>(w) * h * 4, 0),
      rgba_float(float_colors ? static_cast<std::size_t>(w) * h * 4 : 0, 0.0f),
      depth(depth_buffer ? static_cast<std::size_t>(w) * h : 0, 0),
      writes(static_cast<std::size_t>(w) * h, 0),
      background(static_cast<std::size_t>(w) * h * 4, 0) {}

namespace {

template <class T>
T clamp01(T x) {
  return x > T(0) ? (x > T(1) ? T(1) : x) : T(0);
}

// Round to nearest, ties to even (cvtps2dq with the default MXCSR).
template <class T>
int64_t round_even(T x) {
  return static_cast<int64_t>(std::nearbyint(x));
}

// Mesa's util_iround: ties away from zero through x + 0.5 in the value's own precision.
template <class T>
int iround(T x) {
  return x >= T(0) ? static_cast<int>(x + T(0.5)) : static_cast<int>(x - T(0.5));
}

// a * b + c, fused as llvmpipe's fragment shader evaluates planes (llvm.fmuladd on an FMA CPU).
template <class T>
T muladd(T a, T b, T c, bool fused) {
  return fused ? std::fma(a, b, c) : a * b + c;
}

// An attribute plane a(X, Y) = A0 + dadx * X + dady * Y over pixel indices (y down).
template <class T>
struct Plane {
  T a0 = 0, dadx = 0, dady = 0;
  T at(T x, T y, bool fused) const { return muladd(dady, y, muladd(dadx, x, a0, fused), fused); }
};

// The edge functions of a convex primitive in 1/256 pixel, with the fill-rule bias
// (raster_constants.h): pixel (x, y) is inside when e0 + 256 (dcdy y - dcdx x) > 0 for every edge.
template <int N>
struct Edges {
  int64_t e0[N], dcdx[N], dcdy[N];
  // From the snapped corners in order: edge i runs from corner i to corner i + 1.
  Edges(const int64_t (&xs)[N], const int64_t (&ys)[N]) {
    for (int i = 0; i < N; ++i) {
      const int j = (i + 1) % N;
      dcdx[i] = ys[i] - ys[j];
      dcdy[i] = xs[i] - xs[j];
      e0[i] = dcdx[i] * xs[i] - dcdy[i] * ys[i];
      if (dcdx[i] < 0 || (dcdx[i] == 0 && dcdy[i] < 0)) e0[i] += kFillRuleBias;
    }
  }
  bool inside(int x, int y) const {
    for (int i = 0; i < N; ++i)
      if (e0[i] + int64_t(kSubpixelOne) * (dcdy[i] * y - dcdx[i] * x) <= 0) return false;
    return true;
  }
};

// What a primitive's fragments are shaded with: planes of z and 1/w, and colour planes of c/w
// (perspective-correct: multiplied by the reciprocal of the interpolated 1/w) or, flat, the
// provoking vertex's colours.
template <class T>
struct Shading {
  Plane<T> z, w;
  Plane<T> color[2][4];  // primary, secondary (with the colour sum)
  Vec4<T> flat_color[2];
  bool flat = false, sum = false;
};

bool depth_passes(uint32_t func, uint32_t z, uint32_t stored) {
  switch (func) {
    case GL_NEVER: return false;
    case GL_LESS: return z < stored;
    case GL_EQUAL: return z == stored;
    case GL_LEQUAL: return z <= stored;
    case GL_GREATER: return z > stored;
    case GL_NOTEQUAL: return z != stored;
    case GL_GEQUAL: return z >= stored;
    default: return true;
  }
}

}  // namespace

template <Arithmetic A>
Rasterizer<A>::Rasterizer(int width, int height, bool depth_buffer, bool float_colors)
    : fb_(width, height, depth_buffer, float_colors), fma_(A == Arithmetic::Float ? reference_uses_fma() : true) {}

template <Arithmetic A>
void Rasterizer<A>::clear(const ClearRequest& req, const RasterState& state) {
  if (req.color) {
    // util_pack_color's float_to_ubyte gives rint(clamp(c) * 255), as fragments do.
    uint8_t b[4];
    const float c[4] = {req.color_value.x, req.color_value.y, req.color_value.z, req.color_value.w};
    for (int k = 0; k < 4; ++k) b[k] = static_cast<uint8_t>(round_even(clamp01(c[k]) * kColorMax));
    const bool floats = !fb_.rgba_float.empty();
    for (std::size_t i = 0; i < fb_.writes.size(); ++i) {
      for (int k = 0; k < 4; ++k) {
        fb_.rgba8[i * 4 + k] = b[k];
        fb_.background[i * 4 + k] = b[k];
        if (floats) fb_.rgba_float[i * 4 + k] = clamp01(c[k]);
      }
      fb_.writes[i] = 0;
    }
  }
  if (req.depth && fb_.has_depth && state.depth_mask) {
    // util_pack_z: lrint(d * (2^24 - 1)) in double.
    const double d = req.depth_value;
    const uint32_t z = d <= 0.0 ? 0u : (d >= 1.0 ? kDepthMax : static_cast<uint32_t>(std::lrint(d * double(kDepthMax))));
    std::fill(fb_.depth.begin(), fb_.depth.end(), z);
  }
}

template <Arithmetic A>
__attribute__((always_inline)) inline void Rasterizer<A>::fragment(const RasterState& r, int x, int y, T z, const Vec4<T>& primary,
                             const Vec4<T>& secondary) {
  const std::size_t i = fb_.index(x, y);
  if (r.depth_test && fb_.has_depth) {
    // lp_bld_depth: clamp to [0, 1], then rint(z * (2^24 - 1)) in float.
    const uint32_t zi = static_cast<uint32_t>(round_even(clamp01(z) * T(kDepthMax)));
    if (!depth_passes(r.depth_func, zi, fb_.depth[i])) return;
    if (r.depth_mask) fb_.depth[i] = zi;
  }
  // The fragment stage: colour sum (GL 2.1 3.9), clamp, rint(c * 255).
  Vec4<T> out = primary;
  if (r.separate_specular) {
    out.x = primary.x + secondary.x;
    out.y = primary.y + secondary.y;
    out.z = primary.z + secondary.z;
  }
  for (int k = 0; k < 4; ++k) {
    const T c = clamp01(out[k]);
    if (!fb_.rgba_float.empty()) fb_.rgba_float[i * 4 + k] = static_cast<float>(c);
    fb_.rgba8[i * 4 + k] = static_cast<uint8_t>(round_even(c * T(kColorMax)));
  }
  ++fb_.writes[i];
}

template <Arithmetic A>
template <class EdgeFunctions, class FragmentShading>
void Rasterizer<A>::shade(const RasterState& r, const EdgeFunctions& edges, const FragmentShading& s, int x0,
                          int x1, int y0, int y1) {
  if (x1 < x0 || y1 < y0) return;
  // Rows of one primitive touch distinct pixels: large ones are split into bands of rows over
  // threads, with the same result (each pixel sees the same operations in the same order).
  const std::size_t width = std::size_t(x1 - x0 + 1), rows = std::size_t(y1 - y0 + 1);
  parallel_for(rows, std::max<std::size_t>(1, kPixelsPerThread / width), false, [&](std::size_t a, std::size_t b) {
    const int ya = y0 + int(a), yb = y0 + int(b) - 1;
#if defined(__x86_64__)
    if (cpu_has_fma()) {
      shade_fma(r, edges, s, x0, x1, ya, yb);
      return;
    }
#endif
    shade_rows(r, edges, s, x0, x1, ya, yb);
  });
}

#if defined(__x86_64__)
namespace {

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

// Plane::at over eight pixels: muladd(dady, y, muladd(dadx, x, a0)), fused or not.
__attribute__((target("avx2,fma"))) inline __m256 plane_at_avx2(const Plane<float>& p, __m256 fx, __m256 fy,
                                                                 bool fused) {
  const __m256 inner = fused ? _mm256_fmadd_ps(_mm256_set1_ps(p.dadx), fx, _mm256_set1_ps(p.a0))
                             : _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(p.dadx), fx), _mm256_set1_ps(p.a0));
  return fused ? _mm256_fmadd_ps(_mm256_set1_ps(p.dady), fy, inner)
               : _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(p.dady), fy), inner);
}

__attribute__((target("avx2,fma"))) inline __m256 clamp01_avx2(__m256 x) {  // clamp01, NaN to 0
  const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
  const __m256 t = _mm256_blendv_ps(x, one, _mm256_cmp_ps(x, one, _CMP_GT_OQ));
  return _mm256_blendv_ps(zero, t, _mm256_cmp_ps(x, zero, _CMP_GT_OQ));
}

__attribute__((target("avx2,fma"))) inline __m256i lanes_of(unsigned mask) {
  const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  return _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(int(mask)), bit), bit);
}

// Rasterizer::fragment for the covered pixels among x..x+7 of row y (y down): the same depth
// test, colour sum, clamp and round-half-to-even (cvtps2dq under the default MXCSR, as
// nearbyint). The stores hold no arithmetic: eight covered pixels go out in whole vectors (their
// colours transposed to one pixel per quad), fewer pixel by pixel.
template <bool kDepth, bool kSum>
__attribute__((target("avx2,fma"))) void fragments_avx2(Framebuffer& fb, const RasterState& r, int x, int y,
                                                        unsigned mask, __m256 z, const __m256 (&primary)[4],
                                                        const __m256 (&secondary)[4]) {
  const std::size_t i0 = fb.index(x, y);
  if constexpr (kDepth) {
    const __m256i zi = _mm256_cvtps_epi32(_mm256_mul_ps(clamp01_avx2(z), _mm256_set1_ps(float(kDepthMax))));
    auto* depth = reinterpret_cast<int*>(fb.depth.data() + i0);
    const __m256i stored = _mm256_maskload_epi32(depth, lanes_of(mask));  // 24-bit values: signed compares hold
    __m256i pass;
    switch (r.depth_func) {
      case GL_NEVER: pass = _mm256_setzero_si256(); break;
      case GL_LESS: pass = _mm256_cmpgt_epi32(stored, zi); break;
      case GL_EQUAL: pass = _mm256_cmpeq_epi32(zi, stored); break;
      case GL_LEQUAL: pass = _mm256_xor_si256(_mm256_cmpgt_epi32(zi, stored), _mm256_set1_epi32(-1)); break;
      case GL_GREATER: pass = _mm256_cmpgt_epi32(zi, stored); break;
      case GL_NOTEQUAL: pass = _mm256_xor_si256(_mm256_cmpeq_epi32(zi, stored), _mm256_set1_epi32(-1)); break;
      case GL_GEQUAL: pass = _mm256_xor_si256(_mm256_cmpgt_epi32(stored, zi), _mm256_set1_epi32(-1)); break;
      default: pass = _mm256_set1_epi32(-1); break;
    }
    mask &= unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(pass)));
    if (!mask) return;
    if (r.depth_mask) _mm256_maskstore_epi32(depth, lanes_of(mask), zi);
  }
  __m256 c[4];
  __m256i bytes = _mm256_setzero_si256();  // each pixel's RGBA8 as one little-endian 32-bit lane
  for (int k = 0; k < 4; ++k) {
    __m256 out = primary[k];
    if (kSum && k < 3) out = _mm256_add_ps(primary[k], secondary[k]);
    c[k] = clamp01_avx2(out);
    const __m256i q = _mm256_cvtps_epi32(_mm256_mul_ps(c[k], _mm256_set1_ps(kColorMax)));
    bytes = _mm256_or_si256(bytes, _mm256_slli_epi32(q, 8 * k));
  }
  // Transposed: quad L of px[q] is pixel 4L + q's (r, g, b, a).
  const __m256 t0 = _mm256_unpacklo_ps(c[0], c[1]), t1 = _mm256_unpackhi_ps(c[0], c[1]);
  const __m256 t2 = _mm256_unpacklo_ps(c[2], c[3]), t3 = _mm256_unpackhi_ps(c[2], c[3]);
  const __m256 px[4] = {_mm256_shuffle_ps(t0, t2, 0x44), _mm256_shuffle_ps(t0, t2, 0xee),
                        _mm256_shuffle_ps(t1, t3, 0x44), _mm256_shuffle_ps(t1, t3, 0xee)};
  float* rgba = fb.rgba_float.empty() ? nullptr : fb.rgba_float.data() + i0 * 4;
  auto* rgba8 = reinterpret_cast<__m256i_u*>(fb.rgba8.data() + i0 * 4);
  auto* writes = reinterpret_cast<__m256i_u*>(fb.writes.data() + i0);
  if (mask == 0xffu) {
    if (rgba) {
      _mm256_storeu_ps(rgba, _mm256_permute2f128_ps(px[0], px[1], 0x20));
      _mm256_storeu_ps(rgba + 8, _mm256_permute2f128_ps(px[2], px[3], 0x20));
      _mm256_storeu_ps(rgba + 16, _mm256_permute2f128_ps(px[0], px[1], 0x31));
      _mm256_storeu_ps(rgba + 24, _mm256_permute2f128_ps(px[2], px[3], 0x31));
    }
    _mm256_storeu_si256(rgba8, bytes);
    _mm256_storeu_si256(writes, _mm256_add_epi32(_mm256_loadu_si256(writes), _mm256_set1_epi32(1)));
    return;
  }
  const __m256i lanes = lanes_of(mask);
  _mm256_maskstore_epi32(reinterpret_cast<int*>(rgba8), lanes, bytes);
  auto* w = reinterpret_cast<int*>(writes);
  _mm256_maskstore_epi32(w, lanes, _mm256_add_epi32(_mm256_maskload_epi32(w, lanes), _mm256_set1_epi32(1)));
  for (; rgba && mask; mask &= mask - 1) {
    const int l = __builtin_ctz(mask);
    const __m256 v = px[l & 3];
    _mm_storeu_ps(rgba + 4 * l, l < 4 ? _mm256_castps256_ps128(v) : _mm256_extractf128_ps(v, 1));
  }
}

// The float mode's pixel loop eight pixels at a time: the edge functions in 64-bit lanes, the
// planes with the same (fused or unfused) multiply-adds and the same division, lane by lane equal
// to Plane::at; then each covered pixel's fragment in order, as the scalar loop does it. One
// variant per primitive's needs: depth test or not, smooth or flat, colour sum or not, and 1/w
// varying (perspective) or constant (w equal at the corners: an orthographic projection, where
// the 1/w plane has no gradient, so every pixel's 1/w is a0 exactly, 0 * x + a0 fused or not,
// and one division serves).
template <int N, bool kDepth, bool kSmooth, bool kSum, bool kConstantW>
__attribute__((target("avx2,fma"))) void shade_rows_avx2(Framebuffer& fb, const RasterState& r, const Edges<N>& edges,
                                                         const Shading<float>& s, bool fused, int x0, int x1, int y0,
                                                         int y1) {
  const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  __m256 c0[4], c1[4];
  for (int k = 0; k < 4; ++k) c0[k] = _mm256_set1_ps(s.flat_color[0][k]), c1[k] = _mm256_set1_ps(s.flat_color[1][k]);
  const __m256 rw_constant = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_set1_ps(s.w.a0));
  for (int y = y0; y <= y1; ++y) {
    // e_i(x) = e0 + 256 (dcdy y - dcdx x): lanes x..x+3 and x+4..x+7, stepped by -256 dcdx * 8.
    __m256i lo[N], hi[N], step[N];
    for (int i = 0; i < N; ++i) {
      const int64_t base = edges.e0[i] + int64_t(kSubpixelOne) * (edges.dcdy[i] * y - edges.dcdx[i] * x0);
      const int64_t d = int64_t(kSubpixelOne) * edges.dcdx[i];
      lo[i] = _mm256_setr_epi64x(base, base - d, base - 2 * d, base - 3 * d);
      hi[i] = _mm256_setr_epi64x(base - 4 * d, base - 5 * d, base - 6 * d, base - 7 * d);
      step[i] = _mm256_set1_epi64x(8 * d);
    }
    const __m256 fy = _mm256_set1_ps(float(y));
    for (int x = x0; x <= x1; x += 8) {
      __m256i in_lo = _mm256_set1_epi64x(-1), in_hi = in_lo;
      for (int i = 0; i < N; ++i) {
        in_lo = _mm256_and_si256(in_lo, _mm256_cmpgt_epi64(lo[i], _mm256_setzero_si256()));
        in_hi = _mm256_and_si256(in_hi, _mm256_cmpgt_epi64(hi[i], _mm256_setzero_si256()));
        lo[i] = _mm256_sub_epi64(lo[i], step[i]);
        hi[i] = _mm256_sub_epi64(hi[i], step[i]);
      }
      unsigned mask = unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(in_lo))) |
                      (unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(in_hi))) << 4);
      if (x1 - x < 7) mask &= (1u << (x1 - x + 1)) - 1u;
      if (!mask) continue;
      const __m256 fx = _mm256_add_ps(_mm256_set1_ps(float(x)), lane);
      __m256 z{};
      if constexpr (kDepth) z = _mm256_add_ps(plane_at_avx2(s.z, fx, fy, fused), _mm256_setzero_ps());
      if constexpr (kSmooth) {
        const __m256 rw = kConstantW ? rw_constant : _mm256_div_ps(_mm256_set1_ps(1.0f), plane_at_avx2(s.w, fx, fy, fused));
        for (int k = 0; k < 4; ++k) {
          c0[k] = _mm256_mul_ps(plane_at_avx2(s.color[0][k], fx, fy, fused), rw);
          if constexpr (kSum) c1[k] = _mm256_mul_ps(plane_at_avx2(s.color[1][k], fx, fy, fused), rw);
        }
      }
      fragments_avx2<kDepth, kSum>(fb, r, x, y, mask, z, c0, c1);
    }
  }
}

// The sixteen variants for N corners, indexed by variant_bits.
template <int N, int... kBits>
constexpr auto shade_rows_table(std::integer_sequence<int, kBits...>) {
  using Fn = void (*)(Framebuffer&, const RasterState&, const Edges<N>&, const Shading<float>&, bool, int, int, int,
                      int);
  return std::array<Fn, sizeof...(kBits)>{
      &shade_rows_avx2<N, (kBits & 1) != 0, (kBits & 2) != 0, (kBits & 4) != 0, (kBits & 8) != 0>...};
}
template <int N>
constexpr auto kShadeRowsTable = shade_rows_table<N>(std::make_integer_sequence<int, 16>{});

// What a primitive needs (the variant's template arguments, as bits): a flat primitive reads no
// 1/w, so its constant-w bit stays off and it shares the perspective variant.
inline int variant_bits(const Framebuffer& fb, const RasterState& r, const Shading<float>& s) {
  const bool constant_w = !s.flat && s.w.dadx == 0.0f && s.w.dady == 0.0f;
  return (r.depth_test && fb.has_depth ? 1 : 0) | (s.flat ? 0 : 2) | (s.sum ? 4 : 0) | (constant_w ? 8 : 0);
}

template <int N>
void shade_rows_variant(Framebuffer& fb, const RasterState& r, const Edges<N>& edges, const Shading<float>& s,
                        bool fused, int x0, int x1, int y0, int y1) {
  kShadeRowsTable<N>[variant_bits(fb, r, s)](fb, r, edges, s, fused, x0, x1, y0, y1);
}

}  // namespace

// The same operations (-ffp-contract=off still keeps a * b + c unfused where fma_ is off); only
// std::fma becomes an instruction, and the float mode's triangles and lines go eight pixels at
// a time. Runs only on a CPU with FMA (shade checks), AVX2 for the eight-pixel loop.
template <Arithmetic A>
template <class EdgeFunctions, class FragmentShading>
__attribute__((target("fma"))) void Rasterizer<A>::shade_fma(const RasterState& r, const EdgeFunctions& edges,
                                                             const FragmentShading& s, int x0, int x1, int y0,
                                                             int y1) {
  if constexpr (A == Arithmetic::Float) {
    if (cpu_has_avx2()) {
      shade_rows_variant(fb_, r, edges, s, fma_, x0, x1, y0, y1);
      return;
    }
  }
  shade_rows(r, edges, s, x0, x1, y0, y1);
}
#endif

template <Arithmetic A>
template <class EdgeFunctions, class FragmentShading>
__attribute__((always_inline)) inline void Rasterizer<A>::shade_rows(const RasterState& r, const EdgeFunctions& edges,
                                                                     const FragmentShading& s, int x0, int x1,
                                                                     int y0, int y1) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (!edges.inside(x, y)) continue;
      const T fx = T(x), fy = T(y);
      const T z = s.z.at(fx, fy, fma_) + T(0);
      Vec4<T> c0 = s.flat_color[0], c1 = s.flat_color[1];
      if (!s.flat) {
        const T rw = T(1) / s.w.at(fx, fy, fma_);
        for (int k = 0; k < 4; ++k) {
          c0[k] = s.color[0][k].at(fx, fy, fma_) * rw;
          if (s.sum) c1[k] = s.color[1][k].at(fx, fy, fma_) * rw;
        }
      }
      fragment(r, x, y, z, c0, c1);
    }
  }
}

template <Arithmetic A>
void Rasterizer<A>::triangle(const RasterState& r, const PostVertex<T>& a, const PostVertex<T>& b,
                             const PostVertex<T>& c) {
  // lp_setup_tri.c: snap to 1/256 pixel from the centre of pixel (0, 0), ties to even.
  const PostVertex<T>* v[3] = {&a, &b, &c};
  int64_t xs[3], ys[3];
  for (int i = 0; i < 3; ++i) {
    xs[i] = round_even((v[i]->window.x - T(kPixelCentreOffset)) * T(kSubpixelOne));
    ys[i] = round_even((v[i]->window.y - T(kPixelCentreOffset)) * T(kSubpixelOne));
  }
  const int64_t area = (xs[0] - xs[1]) * (ys[2] - ys[0]) - (xs[2] - xs[0]) * (ys[0] - ys[1]);
  if (area == 0) return;  // no pixel centre can be inside; llvmpipe drops it whatever the cull mode
  // area > 0 is counter-clockwise in GL's (y up) window coordinates.
  const bool front = (area > 0) == (r.front_face == GL_CCW);
  if (r.cull && (r.cull_face == GL_FRONT_AND_BACK || (r.cull_face == GL_BACK && !front) ||
                 (r.cull_face == GL_FRONT && front)))
    return;
  if (area < 0) {  // make it counter-clockwise; the provoking v2 keeps its place
    std::swap(v[0], v[1]);
    std::swap(xs[0], xs[1]);
    std::swap(ys[0], ys[1]);
  }
  // GL 2.1 2.14.1: a back-facing polygon takes its back colours (chosen by the snapped area).
  const int face = (r.two_side && !front) ? 1 : 0;

  const Edges<3> edges(xs, ys);
  // Pixel centres (256 X, 256 Y) inside the bounding box, clipped to the framebuffer.
  const int64_t minx = std::min({xs[0], xs[1], xs[2]}), maxx = std::max({xs[0], xs[1], xs[2]});
  const int64_t miny = std::min({ys[0], ys[1], ys[2]}), maxy = std::max({ys[0], ys[1], ys[2]});
  auto ceil_div = [](int64_t p) { return (p + kSubpixelOne - 1) >> kSubpixelBits; };
  const int x0 = static_cast<int>(std::max<int64_t>(0, ceil_div(minx)));
  const int x1 = static_cast<int>(std::min<int64_t>(fb_.width - 1, maxx >> kSubpixelBits));
  const int y0 = static_cast<int>(std::max<int64_t>(0, ceil_div(miny)));
  const int y1 = static_cast<int>(std::min<int64_t>(fb_.height - 1, maxy >> kSubpixelBits));
  if (x0 > x1 || y0 > y1) return;

  // lp_state_setup.c: float planes from the unsnapped positions, anchored at pixel (0, 0).
  const Vec4<T>& p0 = v[0]->window;
  const Vec4<T>& p1 = v[1]->window;
  const Vec4<T>& p2 = v[2]->window;
  const T x0c = p0.x - T(kPixelCentreOffset), y0c = p0.y - T(kPixelCentreOffset);
  const T dx01 = p0.x - p1.x, dy01 = p0.y - p1.y, dx20 = p2.x - p0.x, dy20 = p2.y - p0.y;
  const T ooa = T(1) / (dx01 * dy20 - dy01 * dx20);
  const T dx20o = dx20 * ooa, dy20o = dy20 * ooa, dx01o = dx01 * ooa, dy01o = dy01 * ooa;
  auto plane = [&](T a0, T a1, T a2) {
    Plane<T> p;
    const T da01 = a0 - a1, da20 = a2 - a0;
    p.dadx = da01 * dy20o - da20 * dy01o;
    p.dady = da20 * dx01o - da01 * dx20o;
    p.a0 = a0 - (p.dadx * x0c + p.dady * y0c);
    return p;
  };
  Shading<T> shading;
  shading.z = plane(p0.z, p1.z, p2.z);
  shading.w = plane(p0.w, p1.w, p2.w);
  // Flat colours come from the provoking vertex v2.
  shading.flat = r.shade_model == GL_FLAT;
  shading.sum = r.separate_specular;
  for (int k = 0; k < 4; ++k) {
    auto attr = [&](int which, const PostVertex<T>& vx) {
      return which == 0 ? vx.color[face][k] : vx.secondary[face][k];
    };
    for (int which = 0; which < (shading.sum ? 2 : 1); ++which)
      if (!shading.flat)
        shading.color[which][k] =
            plane(attr(which, *v[0]) * p0.w, attr(which, *v[1]) * p1.w, attr(which, *v[2]) * p2.w);
  }
  shading.flat_color[0] = v[2]->color[face];
  shading.flat_color[1] = v[2]->secondary[face];
  shade(r, edges, shading, x0, x1, y0, y1);
}

template <Arithmetic A>
void Rasterizer<A>::line(const RasterState& r, const PostVertex<T>& a, const PostVertex<T>& b) {
  // lp_setup_line.c try_setup_line: a parallelogram along the major axis with the diamond-exit
  // rule at both ends, widened by round(width) * 256 sub-pixels along the minor axis.
  const PostVertex<T>* v1 = &a;
  const PostVertex<T>* v2 = &b;
  const PostVertex<T>* orig1 = v1;
  const PostVertex<T>* orig2 = v2;
  const T width = std::max(T(1), std::min(T(r.line_width), T(kMaxLineWidth)));
  T dx = v1->window.x - v2->window.x;
  T dy = v1->window.y - v2->window.y;
  const T area = dx * dx + dy * dy;
  if (area == T(0)) return;
  const T ooa = T(1) / area;
  T info_dx = dx, info_dy = dy;
  auto sign = [](T t) { return t >= T(0); };
  auto frac = [](T f) { return f - std::floor(f); };
  const T half = T(kPixelCentreOffset);
  T x1diff = v1->window.x - std::floor(v1->window.x) - half;
  T y1diff = v1->window.y - std::floor(v1->window.y) - half;
  T x2diff = v2->window.x - std::floor(v2->window.x) - half;
  T y2diff = v2->window.y - std::floor(v2->window.y) - half;
  const int fixed_width = iround(width) * kSubpixelOne;
  T xoff = 0, yoff = 0, xoff_end = 0, yoff_end = 0;
  auto snap = [](T f) { return iround(T(kSubpixelOne) * f); };
  int x[4], y[4];
  bool draw_start, draw_end;
  if (std::fabs(dx) >= std::fabs(dy)) {
    const T dydx = dy / dx;
    if (y2diff == T(-0.5) && dy < T(0)) y2diff = T(0.5);
    if (std::fabs(x1diff) + std::fabs(y1diff) < T(0.5)) draw_start = true;
    else if (sign(x1diff) == sign(-dx)) draw_start = false;
    else if (sign(-y1diff) != sign(dy)) draw_start = true;
    else {
      const T yi = frac(v1->window.y) + x1diff * dydx;
      draw_start = yi < T(1) && yi > T(0);
    }
    if (std::fabs(x2diff) + std::fabs(y2diff) < T(0.5)) draw_end = false;
    else if (sign(x2diff) != sign(-dx)) draw_end = false;
    else if (sign(-y2diff) == sign(dy)) draw_end = true;
    else {
      const T yi = frac(v2->window.y) + x2diff * dydx;
      draw_end = yi < T(1) && yi > T(0);
    }
    const bool will_draw_start = sign(-x1diff) != sign(dx);
    const bool will_draw_end = sign(x2diff) == sign(-dx) || x2diff == T(0);
    info_dx *= T(1) + dydx * dydx;
    info_dy = 0;
    if (dx < T(0)) {
      std::swap(v1, v2);
      dx = -dx;
      dy = -dy;
      // The offsets are computed in double in Mesa (0.5 is a double literal there).
      if (will_draw_start != draw_start) {
        xoff_end = T(double(-x1diff) - 0.5);
        yoff_end = xoff_end * dydx;
      }
      if (will_draw_end != draw_end) {
        xoff = T(double(-x2diff) - 0.5);
        yoff = xoff * dydx;
      }
    } else {
      if (will_draw_start != draw_start) {
        xoff = T(double(-x1diff) + 0.5);
        yoff = xoff * dydx;
      }
      if (will_draw_end != draw_end) {
        xoff_end = T(double(-x2diff) + 0.5);
        yoff_end = xoff_end * dydx;
      }
    }
    x[0] = snap(v1->window.x + xoff - half);
    x[1] = snap(v2->window.x + xoff_end - half);
    x[2] = snap(v2->window.x + xoff_end - half);
    x[3] = snap(v1->window.x + xoff - half);
    y[0] = snap(v1->window.y + yoff - half) - fixed_width / 2;
    y[1] = snap(v2->window.y + yoff_end - half) - fixed_width / 2;
    y[2] = snap(v2->window.y + yoff_end - half) + fixed_width / 2;
    y[3] = snap(v1->window.y + yoff - half) + fixed_width / 2;
  } else {
    const T dxdy = dx / dy;
    if (x2diff == T(-0.5) && dx < T(0)) x2diff = T(0.5);
    if (std::fabs(x1diff) + std::fabs(y1diff) < T(0.5)) draw_start = true;
    else if (sign(-y1diff) == sign(dy)) draw_start = false;
    else if (sign(x1diff) != sign(-dx)) draw_start = true;
    else {
      const T xi = frac(v1->window.x) + y1diff * dxdy;
      draw_start = xi < T(1) && xi > T(0);
    }
    if (std::fabs(x2diff) + std::fabs(y2diff) < T(0.5)) draw_end = false;
    else if (sign(-y2diff) != sign(dy)) draw_end = false;
    else if (sign(x2diff) == sign(-dx)) draw_end = true;
    else {
      const T xi = frac(v2->window.x) + y2diff * dxdy;
      draw_end = xi < T(1) && xi >= T(0);
    }
    const bool will_draw_start = sign(y1diff) == sign(dy);
    const bool will_draw_end = sign(-y2diff) == sign(dy) || y2diff == T(0);
    info_dx = 0;
    info_dy *= T(1) + dxdy * dxdy;
    if (dy > T(0)) {
      std::swap(v1, v2);
      dx = -dx;
      dy = -dy;
      if (will_draw_start != draw_start) {
        yoff_end = T(double(-y1diff) + 0.5);
        xoff_end = yoff_end * dxdy;
      }
      if (will_draw_end != draw_end) {
        yoff = T(double(-y2diff) + 0.5);
        xoff = yoff * dxdy;
      }
    } else {
      if (will_draw_start != draw_start) {
        yoff = T(double(-y1diff) - 0.5);
        xoff = yoff * dxdy;
      }
      if (will_draw_end != draw_end) {
        yoff_end = T(double(-y2diff) - 0.5);
        xoff_end = yoff_end * dxdy;
      }
    }
    x[0] = snap(v1->window.x + xoff - half) - fixed_width / 2;
    x[1] = snap(v2->window.x + xoff_end - half) - fixed_width / 2;
    x[2] = snap(v2->window.x + xoff_end - half) + fixed_width / 2;
    x[3] = snap(v1->window.x + xoff - half) + fixed_width / 2;
    y[0] = snap(v1->window.y + yoff - half);
    y[1] = snap(v2->window.y + yoff_end - half);
    y[2] = snap(v2->window.y + yoff_end - half);
    y[3] = snap(v1->window.y + yoff - half);
  }

  const int64_t xs[4] = {x[0], x[1], x[2], x[3]}, ys[4] = {y[0], y[1], y[2], y[3]};
  const Edges<4> edges(xs, ys);
  // The bounding box as Mesa computes it for the bottom-left convention.
  const int mnx = std::min({x[0], x[1], x[2], x[3]}), mxx = std::max({x[0], x[1], x[2], x[3]});
  const int mny = std::min({y[0], y[1], y[2], y[3]}), mxy = std::max({y[0], y[1], y[2], y[3]});
  const int bx0 = std::max(0, (mnx + (kSubpixelOne - 1)) >> kSubpixelBits);
  const int bx1 = std::min(fb_.width - 1, ((mxx + (kSubpixelOne - 1)) >> kSubpixelBits) - 1);
  const int by0 = std::max(0, (mny + (kSubpixelOne - 1) + 1) >> kSubpixelBits);
  const int by1 = std::min(fb_.height - 1, ((mxy + (kSubpixelOne - 1) + 1) >> kSubpixelBits) - 1);
  if (bx0 > bx1 || by0 > by1) return;

  // Coefficients from the ORIGINAL endpoint order (setup_line_coefficients: linear/perspective).
  const Vec4<T>& w1 = orig1->window;
  const Vec4<T>& w2 = orig2->window;
  auto plane = [&](T a1, T a2) {
    Plane<T> p;
    const T da21 = a1 - a2;
    p.dadx = da21 * info_dx * ooa;
    p.dady = da21 * info_dy * ooa;
    p.a0 = a1 - (p.dadx * (w1.x - half) + p.dady * (w1.y - half));
    return p;
  };
  Shading<T> shading;
  shading.z = plane(w1.z, w2.z);
  shading.w = plane(w1.w, w2.w);
  shading.flat = r.shade_model == GL_FLAT;
  shading.sum = r.separate_specular;
  if (!shading.flat)
    for (int k = 0; k < 4; ++k) {
      shading.color[0][k] = plane(orig1->color[0][k] * w1.w, orig2->color[0][k] * w2.w);
      if (shading.sum) shading.color[1][k] = plane(orig1->secondary[0][k] * w1.w, orig2->secondary[0][k] * w2.w);
    }
  // Lines take the front colour; flat lines the second (provoking) endpoint's.
  shading.flat_color[0] = orig2->color[0];
  shading.flat_color[1] = orig2->secondary[0];
  shade(r, edges, shading, bx0, bx1, by0, by1);
}

template <Arithmetic A>
void Rasterizer<A>::point(const RasterState& r, const PostVertex<T>& v) {
  // lp_setup_point.c, "legacy" GL points: a box of round-half-down(size) pixels.
  const T size = std::min(T(r.point_size), T(kMaxPointSize));
  const int adj = 1;  // bottom_edge_rule
  const int x0 = iround(T(kSubpixelOne) * v.window.x);
  const int y0 = iround(T(kSubpixelOne) * v.window.y) - adj;
  const int fixed_width = std::max(kSubpixelOne, (iround(T(kSubpixelOne) * size) + kSubpixelOne / 2 - 1) &
                                                     ~(kSubpixelOne - 1));
  const int n = fixed_width >> kSubpixelBits;
  int bx0, by0;
  if (n == 1) {
    bx0 = x0 >> kSubpixelBits;
    by0 = y0 >> kSubpixelBits;
  } else if (n & 1) {
    bx0 = (x0 >> kSubpixelBits) - (n - 1) / 2;
    by0 = (y0 >> kSubpixelBits) - (n - 1) / 2;
  } else {
    bx0 = ((x0 + kSubpixelOne / 2) >> kSubpixelBits) - n / 2;
    by0 = ((y0 + kSubpixelOne / 2) >> kSubpixelBits) - n / 2;
  }
  const int xa = std::max(0, bx0), xb = std::min(fb_.width - 1, bx0 + n - 1);
  const int ya = std::max(0, by0), yb = std::min(fb_.height - 1, by0 + n - 1);
  // Constant attributes: c/w premultiplied, then multiplied by 1/(1/w) as for every fragment.
  const bool flat = r.shade_model == GL_FLAT;
  const T z = v.window.z + T(0);
  Vec4<T> c0 = v.color[0], c1 = v.secondary[0];
  if (!flat) {
    const T rw = T(1) / v.window.w;
    for (int k = 0; k < 4; ++k) {
      c0[k] = (v.color[0][k] * v.window.w) * rw;
      c1[k] = (v.secondary[0][k] * v.window.w) * rw;
    }
  }
  for (int yy = ya; yy <= yb; ++yy)
    for (int xx = xa; xx <= xb; ++xx) fragment(r, xx, yy, z, c0, c1);
}

template <Arithmetic A>
void Rasterizer<A>::draw(const ProcessedDraw<A>& d, DrawPath path) {
  const DenormalsAreZero fp_env(A == Arithmetic::Float);  // the draw module and llvmpipe setup run FTZ/DAZ
  // GL 2.1 2.14.1 and 3.5.1: with both faces culled no polygon is rasterized, whatever its polygon
  // mode. Every path below would cull each triangle (draw_pipe_cull, or llvmpipe's setup); skipping
  // the draw gives the same pixels without computing its window coordinates.
  const bool polygons = d.mode == GL_TRIANGLES || d.mode == GL_TRIANGLE_STRIP || d.mode == GL_TRIANGLE_FAN ||
                        d.mode == GL_QUADS || d.mode == GL_QUAD_STRIP || d.mode == GL_POLYGON;
  if (polygons && d.raster.cull && d.raster.cull_face == GL_FRONT_AND_BACK) return;
  // Original vertices: clamped colours, llvmpipe's fused viewport transform.
  post_vertices_into<A>(d, fb_.height, /*clamp_colors=*/true, fma_, post_);
  std::vector<PostVertex<T>>& verts = post_;
  const uint32_t n = static_cast<uint32_t>(verts.size());
  // The draw module's segments (draw_split.h): each decides on its own whether it needs the
  // clipper. A streamed chunk brings its own; a whole draw's follow from its mode, size and path.
  if (!d.segments.empty()) {
    for (const Segment& g : d.segments) draw_segment(d, g, verts);
  } else {
    const bool loop_pieces = (variations_ & lighting::kLlvmpipeSplitIndexedLoopChords) != 0;
    for (const Segment& g : split_draw(d.mode, n, path, loop_pieces, d.elements_piece_limit)) draw_segment(d, g, verts);
  }
}

template <Arithmetic A>
void Rasterizer<A>::draw_segment(const ProcessedDraw<A>& d, const Segment& g, std::vector<PostVertex<T>>& verts) {
  const RasterState& r = d.raster;
  const bool flat = r.shade_model == GL_FLAT;
  // What llvmpipe's setup sees as flat: not a draw whose colour is a constant (color_constant).
  const bool setup_flat = flat && !d.color_constant;
  // How fragments get their colour. A constant colour (unlit, no colour array, no colour in vbo's
  // vertex format) is read by Mesa's fixed-function fragment program as the current colour itself
  // (ff_fragment_shader.cpp get_source: STATE_CURRENT_ATTRIB when VARYING_BIT_COL0 is not among
  // the inputs available), never interpolated: every fragment gets it exactly, as a flat colour
  // does, where perspective interpolation of the same value at the corners would round it (a
  // colour such as 0.1, 25.5 steps of 255, then lands on either side of the tie). GL 2.1 3.5.1
  // interpolates, which gives the same colour up to that rounding.
  RasterState shaded = r;
  if (d.color_constant) shaded.shade_model = GL_FLAT;
  const std::array<uint32_t, 2> modes = pipe_polygon_modes(r);
  const bool unfilled = modes[0] != GL_FILL || modes[1] != GL_FILL;
  const DrawPath path = g.path;
  const uint32_t count = g.vertices();
  bool clipped = false;
  for (uint32_t i = 0; i < count && !clipped; ++i) clipped = verts[g.vertex(i)].clipmask != 0;
  // The draw module's primitive pipeline runs for polygon modes or a batch with a clipped
  // vertex; otherwise llvmpipe takes the vertices as they are (lp_setup_vbuf.c).
  const bool pipeline = unfilled || clipped;

  if (!pipeline && g.mode == GL_TRIANGLES && count == 9 && !setup_flat && path != DrawPath::Elements &&
      (variations_ & lighting::kLlvmpipeNineVertexTriangles)) {
    // Known reference defect llvmpipe-nine-vertex-triangles (GL 2.1 3.5 wants all three
    // triangles): lp_setup_analyse_triangles, written for one desktop compositor's window bars,
    // sees a 9-vertex list whose last triangle lies on one row (equal window y) as a rectangle in
    // disguise. It draws the rectangle when the first six vertices have its exact pattern and
    // nothing otherwise; the rectangle is drawn here as the two triangles that make it.
    const PostVertex<T>* v = &verts[g.vertex(0)];  // a triangle list's segment: consecutive vertices
    if (v[6].window.y == v[7].window.y && v[6].window.y == v[8].window.y) {
      const bool rectangle = v[0].window.x == v[1].window.x && v[0].window.x == v[5].window.x &&
                             v[2].window.x == v[3].window.x && v[2].window.x == v[4].window.x &&
                             v[0].window.y == v[3].window.y && v[0].window.y == v[5].window.y &&
                             v[1].window.y == v[2].window.y && v[1].window.y == v[4].window.y;
      if (rectangle) {
        triangle(shaded, v[0], v[1], v[2]);
        triangle(shaded, v[3], v[4], v[5]);
      }
      return;
    }
  }
  std::vector<Primitive> prims = decompose_segment(g, /*setup_closes_loops=*/!pipeline);
  if (!pipeline && g.mode == GL_QUADS && !setup_flat && path != DrawPath::Elements) {
    // lp_setup_draw_arrays splits a smooth quad along v0-v2: (v0, v1, v2), (v0, v2, v3).
    for (std::size_t k = 0; k + 1 < prims.size(); k += 2) {
      const uint32_t q = prims[k].v[0];  // quads decompose to (q, q+1, q+3), (q+1, q+2, q+3)
      prims[k].v[0] = q, prims[k].v[1] = q + 1, prims[k].v[2] = q + 2;
      prims[k + 1].v[0] = q, prims[k + 1].v[1] = q + 2, prims[k + 1].v[2] = q + 3;
    }
  } else if (!pipeline && g.mode == GL_QUAD_STRIP) {
    // llvmpipe's own decomposition emits each quad's two triangles in the other order.
    for (std::size_t k = 0; k + 1 < prims.size(); k += 2) std::swap(prims[k], prims[k + 1]);
  }
  for (Primitive& p : prims)
    for (int k = 0; k < p.count; ++k) p.v[k] = g.vertex(p.v[k]);

  const auto vp = viewport_transform<A>(r, fb_.height);
  const bool front_ccw = r.front_face == GL_CCW;
  for (Primitive p : prims) {
    if (p.count == 1) {
      if (verts[p.v[0]].clipmask == 0) point(shaded, verts[p.v[0]]);  // clipped by its centre
      continue;
    }
    if (p.count == 2) {
      if (pipeline && !clip_line<A>(verts, p, vp, flat)) continue;
      line(shaded, verts[p.v[0]], verts[p.v[1]]);
      continue;
    }
    if (!pipeline) {
      triangle(shaded, verts[p.v[0]], verts[p.v[1]], verts[p.v[2]]);
      continue;
    }
    for (const Primitive& t : clip_triangle<A>(verts, p, vp, flat)) {
      PostVertex<T> v[3] = {verts[t.v[0]], verts[t.v[1]], verts[t.v[2]]};
      const T det = triangle_det(v[0], v[1], v[2]);
      if (r.cull) {  // draw_pipe_cull.c, with the float determinant, before llvmpipe's own cull
        const bool front = det != T(0) && ((det < T(0)) == front_ccw);
        if (r.cull_face == GL_FRONT_AND_BACK || (r.cull_face == GL_FRONT && front) ||
            (r.cull_face == GL_BACK && !front))
          continue;
      }
      if (!unfilled) {
        triangle(shaded, v[0], v[1], v[2]);
        continue;
      }
      // With a polygon mode the draw module, not llvmpipe, does two-sided colour selection.
      RasterState drawn = shaded;
      drawn.two_side = false;
      // Polygon modes: the draw module chooses the back colours (float det), copies the
      // provoking colour for flat shading, then sends edges or vertices to line/point setup.
      if (r.two_side && det * (front_ccw ? T(-1) : T(1)) < T(0))
        for (auto& x : v) {
          x.color[0] = x.color[1];
          x.secondary[0] = x.secondary[1];
        }
      if (flat)
        for (int k = 0; k < 2; ++k) {
          v[k].color[0] = v[2].color[0];
          v[k].secondary[0] = v[2].secondary[0];
        }
      const bool cw = det >= T(0);
      const uint32_t mode = (cw == front_ccw) ? modes[1] : modes[0];
      if (mode == GL_FILL) {
        triangle(drawn, v[0], v[1], v[2]);
      } else if (mode == GL_LINE) {
        if ((t.flags & kEdge2) && v[2].edgeflag) line(drawn, v[2], v[0]);
        if ((t.flags & kEdge0) && v[0].edgeflag) line(drawn, v[0], v[1]);
        if ((t.flags & kEdge1) && v[1].edgeflag) line(drawn, v[1], v[2]);
      } else {
        if ((t.flags & kEdge0) && v[0].edgeflag) point(drawn, v[0]);
        if ((t.flags & kEdge1) && v[1].edgeflag) point(drawn, v[1]);
        if ((t.flags & kEdge2) && v[2].edgeflag) point(drawn, v[2]);
      }
    }
  }
}

template class Rasterizer<Arithmetic::Float>;
template class Rasterizer<Arithmetic::Spec>;

}  // namespace fl::raster
