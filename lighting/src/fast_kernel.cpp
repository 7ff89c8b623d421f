// The fast float-mode kernel (fast_kernel.h). Every operation mirrors one of light_vertex_float's
// in the same order, with the same rounding: products and sums separate (the generic path is
// built with -ffp-contract=off), fused only inside gallivm's pow where the generic path calls
// std::fma. Comments name the generic path's step each block reproduces.
#include "fast_kernel.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include "fixedlight/lighting/fp_env.h"
#include "fixedlight/lighting/parallel.h"

#if defined(__x86_64__)
#include <immintrin.h>
#define FL_FAST_KERNEL 1
#endif

namespace fl::lighting::fast {

#ifndef FL_FAST_KERNEL

bool covers(const DerivedLighting<float>&) { return false; }
void light(const DerivedLighting<float>&, std::span<const LightingInput<float>>, std::span<LitColor<float>>, unsigned) {}

#else

namespace {
bool cpu_has_avx2_fma() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}
}  // namespace

bool covers(const DerivedLighting<float>& d) {
  return cpu_has_avx2_fma() && d.key.lighting && d.key.per_vertex_material == 0 && d.key.color_material == 0 &&
         d.variations == 0 && d.deviations == 0;
}

// Only the functions below are compiled for AVX2 + FMA; they run only after covers() said yes.
#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace {

constexpr int kLanes = 8;
using V = __m256;

struct V3 {
  V x, y, z;
};

inline V splat(float f) { return _mm256_set1_ps(f); }
inline V add(V a, V b) { return _mm256_add_ps(a, b); }
inline V sub(V a, V b) { return _mm256_sub_ps(a, b); }
inline V mul(V a, V b) { return _mm256_mul_ps(a, b); }
inline V div(V a, V b) { return _mm256_div_ps(a, b); }
inline V neg(V a) { return _mm256_xor_ps(a, splat(-0.0f)); }
inline V fabs(V a) { return _mm256_andnot_ps(splat(-0.0f), a); }
inline V select(V mask, V yes, V no) { return _mm256_blendv_ps(no, yes, mask); }
// mesa::max(a, b) = a > b ? a : b and mesa::min(a, b) = a < b ? a : b, NaN cases included.
inline V vmax(V a, V b) { return select(_mm256_cmp_ps(a, b, _CMP_GT_OQ), a, b); }
inline V vmin(V a, V b) { return select(_mm256_cmp_ps(a, b, _CMP_LT_OQ), a, b); }
inline V mad(V a, V b, V c) { return add(mul(a, b), c); }  // mesa::mad, unfused
inline V rsq(V x) { return div(splat(1.0f), _mm256_sqrt_ps(x)); }
inline V rcp(V x) { return div(splat(1.0f), x); }
inline V3 splat3(const Vec3f& v) { return {splat(v.x), splat(v.y), splat(v.z)}; }
inline V3 add3(const V3& a, const V3& b) { return {add(a.x, b.x), add(a.y, b.y), add(a.z, b.z)}; }
inline V3 sub3(const V3& a, const V3& b) { return {sub(a.x, b.x), sub(a.y, b.y), sub(a.z, b.z)}; }
inline V3 scale3(const V3& a, V s) { return {mul(a.x, s), mul(a.y, s), mul(a.z, s)}; }
inline V3 neg3(const V3& a) { return {neg(a.x), neg(a.y), neg(a.z)}; }

// ProgramOps::dot: DP3 x, y, z (tgsi_exec) or z, y, x (gallivm's scalarised NIR).
template <bool kGallivm>
inline V dot(const V3& a, const V3& b) {
  if constexpr (kGallivm) return add(add(mul(a.z, b.z), mul(a.y, b.y)), mul(a.x, b.x));
  return add(add(mul(a.x, b.x), mul(a.y, b.y)), mul(a.z, b.z));
}
template <bool kGallivm>
inline V3 normalize(const V3& v) {
  const V r = rsq(dot<kGallivm>(v, v));
  return scale3(v, r);
}

// mesa::lp_mad, lp_log2, lp_exp2, lp_pow over eight lanes.
inline V lp_mad(V a, V b, V c, bool fused) { return fused ? _mm256_fmadd_ps(a, b, c) : mad(a, b, c); }

inline V lp_log2(V x, bool fused) {
  const __m256i i = _mm256_castps_si256(x);
  const __m256i biased = _mm256_srli_epi32(_mm256_and_si256(i, _mm256_set1_epi32(0x7f800000)), 23);
  const V exponent = _mm256_cvtepi32_ps(_mm256_sub_epi32(biased, _mm256_set1_epi32(127)));
  const V mantissa = _mm256_castsi256_ps(
      _mm256_or_si256(_mm256_and_si256(i, _mm256_set1_epi32(0x007fffff)), _mm256_set1_epi32(0x3f800000)));
  const V y = div(sub(mantissa, splat(1.0f)), add(mantissa, splat(1.0f)));
  const V z = mul(y, y), z2 = mul(z, z);
  V even = splat(float(0.406718052498846252698));
  even = lp_mad(z2, even, splat(float(0.577440339438736392009)), fused);
  even = lp_mad(z2, even, splat(float(2.88539009343309178325)), fused);
  V odd = splat(float(0.403343858251329912514));
  odd = lp_mad(z2, odd, splat(float(0.961791550404184197881)), fused);
  const V p = lp_mad(odd, z, even, fused);
  V r = lp_mad(y, p, exponent, fused);
  r = select(_mm256_cmp_ps(x, splat(INFINITY), _CMP_GE_OQ), splat(INFINITY), r);
  r = select(_mm256_cmp_ps(x, splat(0.0f), _CMP_EQ_OQ), splat(-INFINITY), r);
  r = select(_mm256_cmp_ps(x, splat(0.0f), _CMP_LT_OQ), splat(NAN), r);
  return r;
}

inline V lp_exp2(V x, bool fused) {
  x = select(_mm256_cmp_ps(x, splat(128.0f), _CMP_GT_OQ), splat(128.0f), x);
  x = select(_mm256_cmp_ps(x, splat(-126.99999f), _CMP_LT_OQ), splat(-126.99999f), x);
  const V ip = _mm256_floor_ps(x);
  const V f = sub(x, ip);
  const V scale = _mm256_castsi256_ps(
      _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvttps_epi32(ip), _mm256_set1_epi32(127)), 23));
  const V f2 = mul(f, f);
  V odd = splat(float(0.00187757667519147912699)), even = splat(float(0.00898934009049466391101));
  odd = lp_mad(f2, odd, splat(float(0.0558263180532956664775)), fused);
  even = lp_mad(f2, even, splat(float(0.240153617044375388211)), fused);
  odd = lp_mad(f2, odd, splat(float(0.693153073200168932794)), fused);
  even = lp_mad(f2, even, splat(float(1.0)), fused);
  return mul(scale, lp_mad(odd, f, even, fused));
}

// ProgramOps::pow: gallivm's polynomial pow, or powf lane by lane as tgsi_exec calls it.
template <bool kGallivm>
inline V pow(V x, V y, bool fused) {
  if constexpr (kGallivm) {
    const V r = lp_exp2(mul(lp_log2(x, fused), y), fused);
    return select(_mm256_cmp_ps(x, splat(0.0f), _CMP_EQ_OQ), splat(0.0f), r);
  } else {
    alignas(32) float xs[kLanes], ys[kLanes];
    _mm256_store_ps(xs, x);
    _mm256_store_ps(ys, y);
    for (int k = 0; k < kLanes; ++k) xs[k] = std::pow(xs[k], ys[k]);
    return _mm256_load_ps(xs);
  }
}

struct Col {
  V r, g, b;
};
inline Col mad_col(V f, const Vec4f& c, const Col& acc) {
  return {mad(f, splat(c.x), acc.r), mad(f, splat(c.y), acc.g), mad(f, splat(c.z), acc.b)};
}

struct Lit {
  V x, y, z;
};

// light_one_face_float without variations or deviations, rgb only (alpha is rewritten at the end).
template <bool kGallivm, bool kShininessZero, bool kSeparate>
inline void light_face(const V (&dots)[4], bool has_att, V att, const Vec4f& ambient, const Vec4f& diffuse,
                       const Vec4f& specular, Col& col0, Col& col1, bool fused) {
  Lit lit;
  const V zero = splat(0.0f), one = splat(1.0f);
  if constexpr (kShininessZero) {
    if (has_att) {
      const V d = dots[0];
      lit = {one, vmax(d, zero), select(_mm256_cmp_ps(d, zero, _CMP_GT_OQ), one, zero)};
    } else {
      lit = {vmax(zero, dots[0]), vmax(zero, dots[1]), select(_mm256_cmp_ps(zero, dots[2], _CMP_LT_OQ), one, zero)};
    }
  } else {
    // LIT: (1, max(x, 0), x > 0 ? pow(max(y, 0), clamp(w, -128, 128)) : 0, 1)
    const V y = vmax(dots[1], zero);
    const V w = vmax(vmin(dots[3], splat(128.0f)), splat(-128.0f));
    const V p = pow<kGallivm>(y, w, fused);
    lit = {one, vmax(dots[0], zero), select(_mm256_cmp_ps(dots[0], zero, _CMP_GT_OQ), p, zero)};
  }
  if (has_att) {
    lit = {mul(lit.x, att), mul(lit.y, att), mul(lit.z, att)};
    col0 = mad_col(lit.x, ambient, col0);
  } else {
    col0 = {add(splat(ambient.x), col0.r), add(splat(ambient.y), col0.g), add(splat(ambient.z), col0.b)};
  }
  col0 = mad_col(lit.y, diffuse, col0);
  if constexpr (kSeparate) col1 = mad_col(lit.z, specular, col1);
  else col0 = mad_col(lit.z, specular, col0);
}

// Eight vertices: in[0..count) (count <= 8; the rest of the lanes repeat the last vertex).
template <bool kGallivm, bool kTwoSide, bool kLocalViewer, bool kShininessZero, bool kSeparate>
void light_batch(const DerivedLighting<float>& d, const LightingInput<float>* in, int count, LitColor<float>* out) {
  const LightingKey& key = d.key;
  const bool fused = d.gallivm_fused;
  alignas(32) float px[kLanes], py[kLanes], pz[kLanes], pw[kLanes], nx[kLanes], ny[kLanes], nz[kLanes];
  for (int k = 0; k < kLanes; ++k) {
    const LightingInput<float>& v = in[std::min(k, count - 1)];
    px[k] = v.position.x, py[k] = v.position.y, pz[k] = v.position.z, pw[k] = v.position.w;
    nx[k] = v.normal.x, ny[k] = v.normal.y, nz[k] = v.normal.z;
  }
  // get_transformed_normal
  V3 n{_mm256_load_ps(nx), _mm256_load_ps(ny), _mm256_load_ps(nz)};
  if (key.eye_space) {
    n = {dot<kGallivm>(n, splat3(d.normal_rows[0])), dot<kGallivm>(n, splat3(d.normal_rows[1])),
         dot<kGallivm>(n, splat3(d.normal_rows[2]))};
  }
  if (key.normalize) n = normalize<kGallivm>(n);
  else if (key.eye_space == key.rescale_normal) n = scale3(n, splat(d.normal_scale));

  // get_eye_position, divided by w where w != 1 (the spec's homogeneous V)
  V3 eye_v{};  // V in the generic path: the vertex in the lighting frame
  if (key.needs_eye_position()) {
    const auto& m = d.eye_from_object.m;
    const V x = _mm256_load_ps(px), y = _mm256_load_ps(py), z = _mm256_load_ps(pz), w = _mm256_load_ps(pw);
    auto row = [&](int r) {
      return add(add(add(mul(splat(m[r]), x), mul(splat(m[4 + r]), y)), mul(splat(m[8 + r]), z)), mul(splat(m[12 + r]), w));
    };
    V3 e{row(0), row(1), row(2)};
    const V ew = row(3);
    const V divide = _mm256_cmp_ps(ew, splat(1.0f), _CMP_NEQ_UQ);
    if (_mm256_movemask_ps(divide)) {
      const V inv_w = div(splat(1.0f), ew);
      e = {select(divide, mul(e.x, inv_w), e.x), select(divide, mul(e.y, inv_w), e.y), select(divide, mul(e.z, inv_w), e.z)};
    }
    eye_v = e;
  }
  V3 eye_hat{};
  if constexpr (kLocalViewer) eye_hat = normalize<kGallivm>(eye_v);

  const Vec4f& sf = d.scene_color[kFront];
  const Vec4f& sb = d.scene_color[kBack];
  Col col0{splat(sf.x), splat(sf.y), splat(sf.z)}, col1{splat(0.0f), splat(0.0f), splat(0.0f)};
  Col bfc0{splat(sb.x), splat(sb.y), splat(sb.z)}, bfc1 = col1;
  const V front_shininess = splat(d.material[kFront].shininess), back_shininess = splat(d.material[kBack].shininess);

  for (int li = 0; li < key.enabled_lights; ++li) {
    const DerivedLight<float>& L = d.lights[li];
    V3 vp;
    V dist_sq{}, dist{}, dist_rsq{};
    if (L.key.directional) {
      vp = splat3(L.direction);
    } else {
      const V3 diff = sub3(splat3(L.position.xyz()), eye_v);
      dist_sq = dot<kGallivm>(diff, diff);
      // rsq is 1 / sqrt; the attenuation's distance is the same correctly rounded sqrt, taken once.
      dist = _mm256_sqrt_ps(dist_sq);
      dist_rsq = div(splat(1.0f), dist);
      vp = scale3(diff, dist_rsq);
    }
    bool has_att = false;
    V att = splat(1.0f);
    if (L.key.spot) {
      const V spot = dot<kGallivm>(neg3(vp), splat3(L.spot_direction));
      const V inside = select(_mm256_cmp_ps(splat(L.cos_cutoff), spot, _CMP_LE_OQ), splat(1.0f), splat(0.0f));
      att = mul(inside, pow<kGallivm>(fabs(spot), splat(L.spot_exponent), fused));
      has_att = true;
    }
    if (L.key.attenuated && !L.key.directional) {
      const V d1 = dist;
      const V3 dvec{mul(dist_rsq, d1), d1, kGallivm ? fabs(dist_sq) : mul(d1, d1)};
      const V denom_inv = rcp(dot<kGallivm>(splat3(L.attenuation), dvec));
      att = has_att ? mul(denom_inv, att) : denom_inv;
      has_att = true;
    }
    V dots[4];
    const V ndotvp = dot<kGallivm>(n, vp);
    if constexpr (kShininessZero) {
      dots[0] = dots[1] = dots[2] = dots[3] = ndotvp;
    } else {
      V3 half;
      if constexpr (kLocalViewer) half = normalize<kGallivm>(sub3(vp, eye_hat));
      else if (L.key.directional) half = splat3(L.half_infinite);
      else half = normalize<kGallivm>(add3(vp, splat3(d.eye_z)));
      dots[0] = ndotvp;
      dots[1] = dot<kGallivm>(n, half);
      dots[2] = neg(back_shininess);
      dots[3] = front_shininess;
    }
    light_face<kGallivm, kShininessZero, kSeparate>(dots, has_att, att, L.ambient_product[kFront],
                                                    L.diffuse_product[kFront], L.specular_product[kFront], col0,
                                                    col1, fused);
    if constexpr (kTwoSide) {
      const V bdots[4] = {neg(dots[0]), neg(dots[1]), neg(dots[3]), neg(dots[2])};
      light_face<kGallivm, kShininessZero, kSeparate>(bdots, has_att, att, L.ambient_product[kBack],
                                                      L.diffuse_product[kBack], L.specular_product[kBack], bfc0,
                                                      bfc1, fused);
    }
  }

  alignas(32) float c[12][kLanes];
  const Col* cols[4] = {&col0, &col1, &bfc0, &bfc1};
  for (int i = 0; i < 4; ++i) {
    _mm256_store_ps(c[3 * i], cols[i]->r);
    _mm256_store_ps(c[3 * i + 1], cols[i]->g);
    _mm256_store_ps(c[3 * i + 2], cols[i]->b);
  }
  for (int k = 0; k < count; ++k) {
    LitColor<float>& o = out[k];
    o.primary[kFront] = {c[0][k], c[1][k], c[2][k], sf.w};
    o.secondary[kFront] = kSeparate ? Vec4f{c[3][k], c[4][k], c[5][k], 1.0f} : Vec4f{0.0f, 0.0f, 0.0f, 1.0f};
    if constexpr (kTwoSide) {
      o.primary[kBack] = {c[6][k], c[7][k], c[8][k], sb.w};
      o.secondary[kBack] = kSeparate ? Vec4f{c[9][k], c[10][k], c[11][k], 1.0f} : Vec4f{0.0f, 0.0f, 0.0f, 1.0f};
    } else {
      o.primary[kBack] = o.primary[kFront];
      o.secondary[kBack] = o.secondary[kFront];
    }
  }
}

using BatchFn = void (*)(const DerivedLighting<float>&, const LightingInput<float>*, int, LitColor<float>*);

// The 32 specialisations, indexed by the key's bits.
template <int kBits>
constexpr BatchFn batch_fn() {
  return &light_batch<(kBits & 1) != 0, (kBits & 2) != 0, (kBits & 4) != 0, (kBits & 8) != 0, (kBits & 16) != 0>;
}
template <int... kBits>
constexpr std::array<BatchFn, sizeof...(kBits)> batch_table(std::integer_sequence<int, kBits...>) {
  return {batch_fn<kBits>()...};
}
constexpr auto kBatchTable = batch_table(std::make_integer_sequence<int, 32>{});

}  // namespace

void light(const DerivedLighting<float>& d, std::span<const LightingInput<float>> in, std::span<LitColor<float>> out,
           unsigned threads) {
  const LightingKey& k = d.key;
  const int bits = (d.gallivm ? 1 : 0) | (k.two_side ? 2 : 0) | (k.local_viewer ? 4 : 0) | (k.shininess_zero ? 8 : 0) |
                   (k.separate_specular ? 16 : 0);
  const BatchFn fn = kBatchTable[bits];
  // Threads only pay for large batches; the reference's flush-to-zero setting in every part.
  constexpr std::size_t kMinPerThread = 16384;
  parallel_for(
      in.size(), kMinPerThread, true,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; i += kLanes)
          fn(d, in.data() + i, static_cast<int>(std::min<std::size_t>(kLanes, end - i)), out.data() + i);
      },
      threads);
}

#pragma GCC pop_options

#endif  // FL_FAST_KERNEL

}  // namespace fl::lighting::fast
