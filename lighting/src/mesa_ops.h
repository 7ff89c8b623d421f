// The scalar operations of Mesa's fixed-function vertex program as gallium's tgsi_exec executes
// them (src/gallium/auxiliary/tgsi/tgsi_exec.c, micro_* and exec_lit), and the CPU-side helpers
// of src/mesa/main/macros.h that prepare its constants. Single precision throughout; the build
// has -ffp-contract=off, so a*b + c is a rounded product and a rounded sum, like micro_mad.
#pragma once

#include <cmath>

#include "fixedlight/lighting/vecmath.h"

namespace fl::lighting::mesa {

inline float rsq(float x) { return 1.0f / std::sqrt(x); }  // micro_rsq
inline float rcp(float x) { return 1.0f / x; }              // micro_rcp
inline float pow(float x, float y) { return std::pow(x, y); }  // micro_pow: powf
inline float mad(float a, float b, float c) { return a * b + c; }  // micro_mad, unfused
inline float max(float a, float b) { return a > b ? a : b; }  // micro_max
inline float min(float a, float b) { return a < b ? a : b; }  // micro_min
inline float slt(float a, float b) { return a < b ? 1.0f : 0.0f; }  // micro_slt

// LIT: (1, max(x, 0), x > 0 ? pow(max(y, 0), clamp(w, -128, 128)) : 0, 1).
// `zero_base_is_zero` gives llvmpipe's pow (lp_build_pow: 0 for a zero base, even 0^0).
inline Vec4f lit(const Vec4f& s, bool zero_base_is_zero = false) {
  const float y = max(s.y, 0.0f);
  const float w = max(min(s.w, 128.0f), -128.0f);
  const float p = (zero_base_is_zero && y == 0.0f) ? 0.0f : pow(y, w);
  return {1.0f, max(s.x, 0.0f), s.x > 0.0f ? p : 0.0f, 1.0f};
}

// NORMALIZE_3FV: scale by 1/sqrtf(len^2) unless the length is 0.
inline Vec3f normalize_cpu(Vec3f v) {
  float len = dot(v, v);
  if (len != 0.0f) {
    len = 1.0f / std::sqrt(len);
    v = {v.x * len, v.y * len, v.z * len};
  }
  return v;
}

// The program's own normalisation: DP3, RSQ, MUL (no test for zero).
inline Vec3f normalize_program(const Vec3f& v) {
  const float r = rsq(dot(v, v));
  return {v.x * r, v.y * r, v.z * r};
}

}  // namespace fl::lighting::mesa
