// The fast kernel's body, written once over a vector width: fast_kernel.cpp includes it once per
// instruction set, inside that set's namespace and `#pragma GCC target` region, after defining
// the lane operations it uses (kLanes, V, M, splat, add, sub, mul, div, sqrt, fmadd, floor_v,
// neg, fabs, select, cmp_*, any, load, store, exponent_of, mantissa_of, exp2_scale). Every
// operation is IEEE-exact at any width (correctly rounded add, mul, div, sqrt, fma; exact
// compares, blends and integer bit work), so each width gives the generic path's bits. Vertices
// come in and go out through load_quads, transpose4, quads and store_lit: a vector is read as
// kLanes / 4 quads of four floats, quad q holding vertices 4q..4q+3 of a component or one
// vertex's four components.
//
// No include guard: it is meant to be included more than once, each time into its own namespace.
// It calls nothing from the standard library but powf (a libm symbol), so no inline function of
// another translation unit is instantiated here with this region's instruction set.

struct V3 {
  V x, y, z;
};

// mesa::max and mesa::min: one NaN operand gives the other, else a > b ? a : b (a < b ? a : b).
inline M is_nan(V a) { return cmp_neq_unordered(a, a); }
inline V vmax(V a, V b) { return select(is_nan(a), b, select(is_nan(b), a, select(cmp_gt(a, b), a, b))); }
inline V vmin(V a, V b) { return select(is_nan(a), b, select(is_nan(b), a, select(cmp_lt(a, b), a, b))); }
inline V mad(V a, V b, V c) { return add(mul(a, b), c); }         // mesa::mad, unfused
inline V rsq(V x) { return div(splat(1.0f), sqrt(fabs(x))); }  // mesa::rsq: RSQ of |x|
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

// mesa::lp_mad, lp_log2, lp_exp2, lp_pow over the lanes.
inline V lp_mad(V a, V b, V c, bool fused) { return fused ? fmadd(a, b, c) : mad(a, b, c); }

inline V lp_log2(V x, bool fused) {
  const V exponent = exponent_of(x);  // float(biased exponent - 127)
  const V mantissa = mantissa_of(x);  // the mantissa with the exponent of 1.0: [1, 2)
  const V y = div(sub(mantissa, splat(1.0f)), add(mantissa, splat(1.0f)));
  const V z = mul(y, y), z2 = mul(z, z);
  V even = splat(float(0.406718052498846252698));
  even = lp_mad(z2, even, splat(float(0.577440339438736392009)), fused);
  even = lp_mad(z2, even, splat(float(2.88539009343309178325)), fused);
  V odd = splat(float(0.403343858251329912514));
  odd = lp_mad(z2, odd, splat(float(0.961791550404184197881)), fused);
  const V p = lp_mad(odd, z, even, fused);
  V r = lp_mad(y, p, exponent, fused);
  r = select(cmp_ge(x, splat(INFINITY)), splat(INFINITY), r);
  r = select(cmp_eq(x, splat(0.0f)), splat(-INFINITY), r);
  r = select(cmp_lt(x, splat(0.0f)), splat(NAN), r);
  return r;
}

inline V lp_exp2(V x, bool fused) {
  x = select(cmp_gt(x, splat(128.0f)), splat(128.0f), x);
  x = select(cmp_lt(x, splat(-126.99999f)), splat(-126.99999f), x);
  const V ip = floor_v(x);
  const V f = sub(x, ip);
  const V scale = exp2_scale(ip);  // 2^ip built in the exponent field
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
    return select(cmp_eq_unordered(x, splat(0.0f)), splat(0.0f), r);  // 0 or NaN base: 0
  } else {
    alignas(64) float xs[kLanes], ys[kLanes];
    store(xs, x);
    store(ys, y);
    for (int k = 0; k < kLanes; ++k) xs[k] = ::powf(xs[k], ys[k]);
    return load(xs);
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
      lit = {one, vmax(d, zero), select(cmp_gt(d, zero), one, zero)};
    } else {
      lit = {vmax(zero, dots[0]), vmax(zero, dots[1]), select(cmp_lt(zero, dots[2]), one, zero)};
    }
  } else {
    // LIT: (1, max(x, 0), 0 >= x ? 0 : pow(max(y, 0), clamp(w, -128, 128)), 1)
    const V y = vmax(dots[1], zero);
    const V w = vmax(vmin(dots[3], splat(128.0f)), splat(-128.0f));
    const V p = pow<kGallivm>(y, w, fused);
    lit = {one, vmax(dots[0], zero), select(cmp_ge(zero, dots[0]), zero, p)};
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

// kLanes vertices: in[0..count) (count <= kLanes; the other lanes repeat the last vertex).
template <bool kGallivm, bool kTwoSide, bool kLocalViewer, bool kShininessZero, bool kSeparate>
void light_batch(const DerivedLighting<float>& d, const LightingInput<float>* in, int count, LitColor<float>* out) {
  const LightingKey& key = d.key;
  const bool fused = d.gallivm_fused;
  // The vertices' positions and normals, turned from one vertex per 128-bit quad into one
  // component per vector (the normal's quad carries the colour's red as its fourth float).
  V x, y, z, w, nx, ny, nz, unused;
  transpose4(load_quads(in, count, 0, 0), load_quads(in, count, 1, 0), load_quads(in, count, 2, 0),
             load_quads(in, count, 3, 0), x, y, z, w);
  transpose4(load_quads(in, count, 0, 4), load_quads(in, count, 1, 4), load_quads(in, count, 2, 4),
             load_quads(in, count, 3, 4), nx, ny, nz, unused);
  // get_transformed_normal
  V3 n{nx, ny, nz};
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
    auto row = [&](int r) {
      return add(add(add(mul(splat(m[r]), x), mul(splat(m[4 + r]), y)), mul(splat(m[8 + r]), z)), mul(splat(m[12 + r]), w));
    };
    V3 e{row(0), row(1), row(2)};
    const V ew = row(3);
    const M divide = cmp_neq_unordered(ew, splat(1.0f));
    if (any(divide)) {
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
      dist = sqrt(dist_sq);
      dist_rsq = div(splat(1.0f), dist);
      vp = scale3(diff, dist_rsq);
    }
    bool has_att = false;
    V att = splat(1.0f);
    if (L.key.spot) {
      const V spot = dot<kGallivm>(neg3(vp), splat3(L.spot_direction));
      const V inside = select(cmp_le(splat(L.cos_cutoff), spot), splat(1.0f), splat(0.0f));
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

  // Back to one vertex per quad: each LitColor is written whole, its four colours at once.
  V pf[4], pb[4], spf[4], spb[4];
  transpose4(col0.r, col0.g, col0.b, splat(sf.w), pf[0], pf[1], pf[2], pf[3]);
  if constexpr (kTwoSide) transpose4(bfc0.r, bfc0.g, bfc0.b, splat(sb.w), pb[0], pb[1], pb[2], pb[3]);
  if constexpr (kSeparate) {
    transpose4(col1.r, col1.g, col1.b, splat(1.0f), spf[0], spf[1], spf[2], spf[3]);
    if constexpr (kTwoSide) transpose4(bfc1.r, bfc1.g, bfc1.b, splat(1.0f), spb[0], spb[1], spb[2], spb[3]);
  } else {
    spf[0] = spf[1] = spf[2] = spf[3] = quads(0.0f, 0.0f, 0.0f, 1.0f);  // (0, 0, 0, 1): no secondary colour
  }
  const V* back = kTwoSide ? pb : pf;  // one-sided: the back colours are the front ones
  const V* back_secondary = kTwoSide && kSeparate ? spb : spf;
  // Vertex j sits in quad j / 4 of the vectors numbered j % 4.
  for (int j = 0; j < count; ++j) store_lit(out + j, pf[j & 3], back[j & 3], spf[j & 3], back_secondary[j & 3], j >> 2);
}

// The 32 specialisations, indexed by key_bits() (fast_kernel.cpp).
template <int kBits>
constexpr BatchFn batch_fn() {
  return &light_batch<(kBits & 1) != 0, (kBits & 2) != 0, (kBits & 4) != 0, (kBits & 8) != 0, (kBits & 16) != 0>;
}
template <int... kBits>
constexpr std::array<BatchFn, sizeof...(kBits)> batch_table(std::integer_sequence<int, kBits...>) {
  return {batch_fn<kBits>()...};
}
constexpr auto kBatchTable = batch_table(std::make_integer_sequence<int, 32>{});

// Lights in[begin, end) into out, kLanes vertices at a time (lanes are independent, so where a
// thread's range starts does not change any vertex's result).
inline void light_range(int bits, const DerivedLighting<float>& d, const LightingInput<float>* in,
                        LitColor<float>* out, std::size_t begin, std::size_t end) {
  const BatchFn fn = kBatchTable[bits];
  for (std::size_t i = begin; i < end; i += kLanes)
    fn(d, in + i, static_cast<int>(end - i < std::size_t(kLanes) ? end - i : kLanes), out + i);
}
