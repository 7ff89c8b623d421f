// Matrices: Mesa's float GLmatrix behaviour (m_matrix.c, u_math.c util_invert_mat4x4) and the
// spec's double matrices.
#include "fixedlight/raster/matrix.h"

#include <cmath>
#include <cstring>
#include <numbers>
#include <utility>

namespace fl::raster {
namespace {

constexpr uint32_t kGeometryFlags = MesaMatrix::kGeneral | MesaMatrix::kRotation |
                                    MesaMatrix::kTranslation | MesaMatrix::kUniformScale |
                                    MesaMatrix::kGeneralScale | MesaMatrix::kGeneral3D |
                                    MesaMatrix::kPerspective | MesaMatrix::kSingular;
constexpr uint32_t kDirtyAll =
    MesaMatrix::kDirtyType | MesaMatrix::kDirtyFlags | MesaMatrix::kDirtyInverse;
constexpr uint32_t kAnglePreserving =
    MesaMatrix::kRotation | MesaMatrix::kTranslation | MesaMatrix::kUniformScale;
constexpr uint32_t kLengthPreserving = MesaMatrix::kRotation | MesaMatrix::kTranslation;
constexpr uint32_t kFlags3D = MesaMatrix::kRotation | MesaMatrix::kTranslation |
                              MesaMatrix::kUniformScale | MesaMatrix::kGeneralScale |
                              MesaMatrix::kGeneral3D;

// True when every geometry flag set is inside `allowed` (m_matrix.c TEST_MAT_FLAGS).
constexpr bool only_flags(uint32_t flags, uint32_t allowed) {
  return (kGeometryFlags & ~allowed & flags) == 0;
}

// Element access by (row, column) on a column-major array.
inline float& at(float* m, int r, int c) { return m[c * 4 + r]; }
inline float at(const float* m, int r, int c) { return m[c * 4 + r]; }

void matmul4(float* product, const float* a, const float* b) {
  // product may alias a: each row of a is read before it is written.
  for (int i = 0; i < 4; ++i) {
    const float ai0 = at(a, i, 0), ai1 = at(a, i, 1), ai2 = at(a, i, 2), ai3 = at(a, i, 3);
    for (int j = 0; j < 4; ++j)
      at(product, i, j) = ai0 * at(b, 0, j) + ai1 * at(b, 1, j) + ai2 * at(b, 2, j) + ai3 * at(b, 3, j);
  }
}

// Both operands known to have (0, 0, 0, 1) as their last row.
void matmul34(float* product, const float* a, const float* b) {
  for (int i = 0; i < 3; ++i) {
    const float ai0 = at(a, i, 0), ai1 = at(a, i, 1), ai2 = at(a, i, 2), ai3 = at(a, i, 3);
    for (int j = 0; j < 3; ++j)
      at(product, i, j) = ai0 * at(b, 0, j) + ai1 * at(b, 1, j) + ai2 * at(b, 2, j);
    at(product, i, 3) = ai0 * at(b, 0, 3) + ai1 * at(b, 1, 3) + ai2 * at(b, 2, 3) + ai3;
  }
  at(product, 3, 0) = 0.0f;
  at(product, 3, 1) = 0.0f;
  at(product, 3, 2) = 0.0f;
  at(product, 3, 3) = 1.0f;
}

// Gauss-Jordan elimination with partial pivoting, in util_invert_mat4x4's order of operations.
bool invert_general(float* out, const float* m) {
  float rows[4][8];
  float* r[4] = {rows[0], rows[1], rows[2], rows[3]};
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 4; ++c) r[i][c] = at(m, i, c);
    for (int c = 4; c < 8; ++c) r[i][c] = (c - 4 == i) ? 1.0f : 0.0f;
  }
  // Subtract multiple k of row p from row q for columns [from, 8); the augmented half skips
  // zero pivot-row entries as the reference does.
  auto eliminate = [](float* q, const float* p, float k, int col) {
    if (col < 4 || p[col] != 0.0f) q[col] -= k * p[col];
  };
  for (int pivot = 0; pivot < 3; ++pivot) {
    for (int i = 3; i > pivot; --i)
      if (std::fabs(r[i][pivot]) > std::fabs(r[i - 1][pivot])) std::swap(r[i], r[i - 1]);
    if (r[pivot][pivot] == 0.0f) return false;
    float k[4];
    for (int i = pivot + 1; i < 4; ++i) k[i] = r[i][pivot] / r[pivot][pivot];
    // Column by column, each row below the pivot (the reference interleaves rows per column).
    for (int col = pivot + 1; col < 8; ++col) {
      if (col >= 4 && r[pivot][col] == 0.0f && pivot < 2) continue;
      for (int i = pivot + 1; i < 4; ++i) {
        if (pivot == 2 || col < 4) {
          r[i][col] -= k[i] * r[pivot][col];
        } else {
          eliminate(r[i], r[pivot], k[i], col);
        }
      }
    }
  }
  if (r[3][3] == 0.0f) return false;
  // Back substitution.
  float s = 1.0f / r[3][3];
  for (int c = 4; c < 8; ++c) r[3][c] *= s;
  float m2 = r[2][3];
  s = 1.0f / r[2][2];
  for (int c = 4; c < 8; ++c) r[2][c] = s * (r[2][c] - r[3][c] * m2);
  float m1 = r[1][3];
  for (int c = 4; c < 8; ++c) r[1][c] -= r[3][c] * m1;
  float m0 = r[0][3];
  for (int c = 4; c < 8; ++c) r[0][c] -= r[3][c] * m0;
  m1 = r[1][2];
  s = 1.0f / r[1][1];
  for (int c = 4; c < 8; ++c) r[1][c] = s * (r[1][c] - r[2][c] * m1);
  m0 = r[0][2];
  for (int c = 4; c < 8; ++c) r[0][c] -= r[2][c] * m0;
  m0 = r[0][1];
  s = 1.0f / r[0][0];
  for (int c = 4; c < 8; ++c) r[0][c] = s * (r[0][c] - r[1][c] * m0);
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) at(out, i, c) = r[i][c + 4];
  return true;
}

// Inverse of a general affine matrix by the adjugate of its 3x3 part (invert_matrix_3d_general).
bool invert_3d_general(float* out, const float* in) {
  float pos = 0.0f, neg = 0.0f, t;
  auto accumulate = [&](float v) {
    if (v >= 0.0f) pos += v; else neg += v;
  };
  t = at(in, 0, 0) * at(in, 1, 1) * at(in, 2, 2); accumulate(t);
  t = at(in, 1, 0) * at(in, 2, 1) * at(in, 0, 2); accumulate(t);
  t = at(in, 2, 0) * at(in, 0, 1) * at(in, 1, 2); accumulate(t);
  t = -at(in, 2, 0) * at(in, 1, 1) * at(in, 0, 2); accumulate(t);
  t = -at(in, 1, 0) * at(in, 0, 1) * at(in, 2, 2); accumulate(t);
  t = -at(in, 0, 0) * at(in, 2, 1) * at(in, 1, 2); accumulate(t);
  float det = pos + neg;
  if (std::fabs(det) < 1e-25f) return false;
  det = 1.0f / det;
  at(out, 0, 0) = ((at(in, 1, 1) * at(in, 2, 2) - at(in, 2, 1) * at(in, 1, 2)) * det);
  at(out, 0, 1) = (-(at(in, 0, 1) * at(in, 2, 2) - at(in, 2, 1) * at(in, 0, 2)) * det);
  at(out, 0, 2) = ((at(in, 0, 1) * at(in, 1, 2) - at(in, 1, 1) * at(in, 0, 2)) * det);
  at(out, 1, 0) = (-(at(in, 1, 0) * at(in, 2, 2) - at(in, 2, 0) * at(in, 1, 2)) * det);
  at(out, 1, 1) = ((at(in, 0, 0) * at(in, 2, 2) - at(in, 2, 0) * at(in, 0, 2)) * det);
  at(out, 1, 2) = (-(at(in, 0, 0) * at(in, 1, 2) - at(in, 1, 0) * at(in, 0, 2)) * det);
  at(out, 2, 0) = ((at(in, 1, 0) * at(in, 2, 1) - at(in, 2, 0) * at(in, 1, 1)) * det);
  at(out, 2, 1) = (-(at(in, 0, 0) * at(in, 2, 1) - at(in, 2, 0) * at(in, 0, 1)) * det);
  at(out, 2, 2) = ((at(in, 0, 0) * at(in, 1, 1) - at(in, 1, 0) * at(in, 0, 1)) * det);
  for (int i = 0; i < 3; ++i)
    at(out, i, 3) = -(at(in, 0, 3) * at(out, i, 0) + at(in, 1, 3) * at(out, i, 1) +
                      at(in, 2, 3) * at(out, i, 2));
  return true;
}

const float kIdentity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

}  // namespace

bool MesaMatrix::length_preserving() const { return only_flags(flags_, kLengthPreserving); }

void MesaMatrix::load_identity() {
  // Mesa keeps the geometry flags of whatever the matrix was (only the dirty bits are cleared);
  // later analysis from flags sees them. Reproduced because the lighting frame depends on it.
  m_ = Mat4f::identity();
  inv_ = Mat4f::identity();
  type_ = Type::Identity;
  flags_ &= ~kDirtyAll;
}

void MesaMatrix::load(const float m[16]) {
  std::memcpy(m_.m.data(), m, sizeof(float) * 16);
  flags_ = kGeneral | kDirtyAll;
}

void MesaMatrix::multiply(const float m[16]) {
  flags_ |= kGeneral | kDirtyAll;
  matmul4(m_.m.data(), m_.m.data(), m);
}

void MesaMatrix::multiply_by(const float m[16], uint32_t flags) {
  flags_ |= flags | kDirtyType | kDirtyInverse;
  if (only_flags(flags_, kFlags3D))
    matmul34(m_.m.data(), m_.m.data(), m);
  else
    matmul4(m_.m.data(), m_.m.data(), m);
}

void MesaMatrix::rotate(float angle, float x, float y, float z) {
  // matrix.c matrix_rotate: a zero angle changes nothing, not even the flags. (Multiplying by the
  // identity here would set MAT_FLAG_ROTATION, and a later glScalef would then be inverted as a
  // rotation with a scale, 1.3 / 1.69 instead of 1 / 1.3: ulps off in every normal.)
  if (angle == 0.0f) return;
  // The angle goes to radians in double and to sinf/cosf as a float (m_matrix.c).
  const float s = std::sin(static_cast<float>(angle * M_PI / 180.0));
  const float c = std::cos(static_cast<float>(angle * M_PI / 180.0));
  float m[16];
  std::memcpy(m, kIdentity, sizeof m);
  bool axis_aligned = false;
  if (x == 0.0f) {
    if (y == 0.0f) {
      if (z != 0.0f) {  // about z
        axis_aligned = true;
        at(m, 0, 0) = c;
        at(m, 1, 1) = c;
        at(m, 0, 1) = z < 0.0f ? s : -s;
        at(m, 1, 0) = z < 0.0f ? -s : s;
      }
    } else if (z == 0.0f) {  // about y
      axis_aligned = true;
      at(m, 0, 0) = c;
      at(m, 2, 2) = c;
      at(m, 0, 2) = y < 0.0f ? -s : s;
      at(m, 2, 0) = y < 0.0f ? s : -s;
    }
  } else if (y == 0.0f && z == 0.0f) {  // about x
    axis_aligned = true;
    at(m, 1, 1) = c;
    at(m, 2, 2) = c;
    at(m, 1, 2) = x < 0.0f ? s : -s;
    at(m, 2, 1) = x < 0.0f ? -s : s;
  }
  if (!axis_aligned) {
    const float mag = std::sqrt(x * x + y * y + z * z);
    if (mag <= 1.0e-4f) return;  // no rotation at all, flags untouched
    x /= mag;
    y /= mag;
    z /= mag;
    const float xx = x * x, yy = y * y, zz = z * z, xy = x * y, yz = y * z, zx = z * x;
    const float xs = x * s, ys = y * s, zs = z * s, one_c = 1.0f - c;
    at(m, 0, 0) = (one_c * xx) + c;
    at(m, 0, 1) = (one_c * xy) - zs;
    at(m, 0, 2) = (one_c * zx) + ys;
    at(m, 1, 0) = (one_c * xy) + zs;
    at(m, 1, 1) = (one_c * yy) + c;
    at(m, 1, 2) = (one_c * yz) - xs;
    at(m, 2, 0) = (one_c * zx) - ys;
    at(m, 2, 1) = (one_c * yz) + xs;
    at(m, 2, 2) = (one_c * zz) + c;
  }
  multiply_by(m, kRotation);
}

void MesaMatrix::translate(float x, float y, float z) {
  float* m = m_.m.data();
  m[12] = m[0] * x + m[4] * y + m[8] * z + m[12];
  m[13] = m[1] * x + m[5] * y + m[9] * z + m[13];
  m[14] = m[2] * x + m[6] * y + m[10] * z + m[14];
  m[15] = m[3] * x + m[7] * y + m[11] * z + m[15];
  flags_ |= kTranslation | kDirtyType | kDirtyInverse;
}

void MesaMatrix::scale(float x, float y, float z) {
  float* m = m_.m.data();
  for (int i = 0; i < 4; ++i) {
    m[i] *= x;
    m[4 + i] *= y;
    m[8 + i] *= z;
  }
  if (std::fabs(x - y) < 1e-8f && std::fabs(x - z) < 1e-8f)
    flags_ |= kUniformScale;
  else
    flags_ |= kGeneralScale;
  flags_ |= kDirtyType | kDirtyInverse;
}

void MesaMatrix::frustum(float l, float r, float b, float t, float n, float f) {
  const float x = (2.0f * n) / (r - l);
  const float y = (2.0f * n) / (t - b);
  const float a = (r + l) / (r - l);
  const float bb = (t + b) / (t - b);
  const float c = -(f + n) / (f - n);
  const float d = -(2.0f * f * n) / (f - n);
  const float m[16] = {x, 0, 0, 0, 0, y, 0, 0, a, bb, c, -1.0f, 0, 0, d, 0};
  multiply_by(m, kPerspective);
}

void MesaMatrix::ortho(float l, float r, float b, float t, float n, float f) {
  float m[16] = {};
  at(m, 0, 0) = 2.0f / (r - l);
  at(m, 0, 3) = -(r + l) / (r - l);
  at(m, 1, 1) = 2.0f / (t - b);
  at(m, 1, 3) = -(t + b) / (t - b);
  at(m, 2, 2) = -2.0f / (f - n);
  at(m, 2, 3) = -(f + n) / (f - n);
  at(m, 3, 3) = 1.0f;
  multiply_by(m, kGeneralScale | kTranslation);
}

void MesaMatrix::analyse_from_scratch() {
  const float* m = m_.m.data();
  uint32_t zero = 0;  // bit i: m[i] == 0
  for (int i = 0; i < 16; ++i)
    if (m[i] == 0.0f) zero |= 1u << i;
  const bool one0 = m[0] == 1.0f, one5 = m[5] == 1.0f, one10 = m[10] == 1.0f, one15 = m[15] == 1.0f;
  auto zeros = [&](std::initializer_list<int> idx) {
    for (int i : idx)
      if (!(zero & (1u << i))) return false;
    return true;
  };
  flags_ &= ~kGeometryFlags;
  if (!zeros({12, 13, 14})) flags_ |= kTranslation;
  auto sq = [](float v) { return v * v; };
  const float eps2 = sq(1e-6f);
  if (one0 && one5 && one10 && one15 && zeros({1, 2, 3, 4, 6, 7, 8, 9, 11, 12, 13, 14})) {
    type_ = Type::Identity;
  } else if (zeros({1, 2, 3, 4, 6, 7, 8, 9, 11, 14}) && one10 && one15) {
    type_ = Type::TwoDNoRot;
    if (!(one0 && one5)) flags_ |= kGeneralScale;
  } else if (zeros({2, 3, 6, 7, 8, 9, 11, 14}) && one10 && one15) {
    const float mm = m[0] * m[0] + m[1] * m[1];
    const float m4m4 = m[4] * m[4] + m[5] * m[5];
    const float mm4 = m[0] * m[4] + m[1] * m[5];
    type_ = Type::TwoD;
    if (sq(mm - 1) > eps2 || sq(m4m4 - 1) > eps2) flags_ |= kGeneralScale;
    flags_ |= sq(mm4) > eps2 ? kGeneral3D : kRotation;
  } else if (zeros({1, 2, 3, 4, 6, 7, 8, 9, 11}) && one15) {
    type_ = Type::ThreeDNoRot;
    if (sq(m[0] - m[5]) < eps2 && sq(m[0] - m[10]) < eps2) {
      if (sq(m[0] - 1.0f) > eps2) flags_ |= kUniformScale;
    } else {
      flags_ |= kGeneralScale;
    }
  } else if (zeros({3, 7, 11}) && one15) {
    const Vec3f c0{m[0], m[1], m[2]}, c1v{m[4], m[5], m[6]}, c2v{m[8], m[9], m[10]};
    const float c1 = dot(c0, c0), c2 = dot(c1v, c1v), c3 = dot(c2v, c2v);
    const float d1 = dot(c0, c1v);
    type_ = Type::ThreeD;
    if (sq(c1 - c2) < eps2 && sq(c1 - c3) < eps2) {
      if (sq(c1 - 1.0f) > eps2) flags_ |= kUniformScale;
    } else {
      flags_ |= kGeneralScale;
    }
    if (sq(d1) < eps2) {
      // CROSS3(cp, m, m+4) then SUB_3V(cp, cp, m+8)
      const Vec3f cp{c0.y * c1v.z - c0.z * c1v.y, c0.z * c1v.x - c0.x * c1v.z,
                     c0.x * c1v.y - c0.y * c1v.x};
      const Vec3f diff = cp - c2v;
      flags_ |= dot(diff, diff) < eps2 ? kRotation : kGeneral3D;
    } else {
      flags_ |= kGeneral3D;
    }
  } else if (zeros({1, 2, 3, 4, 6, 7, 12, 13, 15}) && m[11] == -1.0f) {
    type_ = Type::Perspective;
    flags_ |= kGeneral;
  } else {
    type_ = Type::General;
    flags_ |= kGeneral;
  }
}

void MesaMatrix::analyse_from_flags() {
  const float* m = m_.m.data();
  if (only_flags(flags_, 0)) {
    type_ = Type::Identity;
  } else if (only_flags(flags_, kTranslation | kUniformScale | kGeneralScale)) {
    type_ = (m[10] == 1.0f && m[14] == 0.0f) ? Type::TwoDNoRot : Type::ThreeDNoRot;
  } else if (only_flags(flags_, kFlags3D)) {
    type_ = (m[8] == 0.0f && m[9] == 0.0f && m[2] == 0.0f && m[6] == 0.0f && m[10] == 1.0f &&
             m[14] == 0.0f)
                ? Type::TwoD
                : Type::ThreeD;
  } else if (m[4] == 0.0f && m[12] == 0.0f && m[1] == 0.0f && m[13] == 0.0f && m[2] == 0.0f &&
             m[6] == 0.0f && m[3] == 0.0f && m[7] == 0.0f && m[11] == -1.0f && m[15] == 0.0f) {
    type_ = Type::Perspective;
  } else {
    type_ = Type::General;
  }
}

void MesaMatrix::invert() {
  const float* in = m_.m.data();
  float* out = inv_.m.data();
  bool ok = true;
  switch (type_) {
    case Type::General:
    case Type::Perspective:  // Mesa's perspective inverse is disabled: the general one runs
      ok = invert_general(out, in);
      break;
    case Type::Identity:
      std::memcpy(out, kIdentity, sizeof kIdentity);
      break;
    case Type::ThreeDNoRot:
    case Type::TwoDNoRot: {
      const bool two_d = type_ == Type::TwoDNoRot;
      if (at(in, 0, 0) == 0 || at(in, 1, 1) == 0 || (!two_d && at(in, 2, 2) == 0)) {
        ok = false;
        break;
      }
      std::memcpy(out, kIdentity, sizeof kIdentity);
      const int n = two_d ? 2 : 3;
      for (int i = 0; i < n; ++i) at(out, i, i) = 1.0f / at(in, i, i);
      if (flags_ & kTranslation)
        for (int i = 0; i < n; ++i) at(out, i, 3) = -(at(in, i, 3) * at(out, i, i));
      break;
    }
    case Type::TwoD:
    case Type::ThreeD: {
      // invert_matrix_3d
      if (!only_flags(flags_, kAnglePreserving)) {
        ok = invert_3d_general(out, in);
        break;
      }
      if (flags_ & kUniformScale) {
        float sc = at(in, 0, 0) * at(in, 0, 0) + at(in, 0, 1) * at(in, 0, 1) + at(in, 0, 2) * at(in, 0, 2);
        if (sc == 0.0f) {
          ok = false;
          break;
        }
        sc = 1.0f / sc;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) at(out, r, c) = sc * at(in, c, r);
      } else if (flags_ & kRotation) {
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) at(out, r, c) = at(in, c, r);
      } else {  // pure translation
        std::memcpy(out, kIdentity, sizeof kIdentity);
        for (int i = 0; i < 3; ++i) at(out, i, 3) = -at(in, i, 3);
        break;
      }
      if (flags_ & kTranslation) {
        for (int i = 0; i < 3; ++i)
          at(out, i, 3) = -(at(in, 0, 3) * at(out, i, 0) + at(in, 1, 3) * at(out, i, 1) +
                            at(in, 2, 3) * at(out, i, 2));
      } else {
        at(out, 0, 3) = at(out, 1, 3) = at(out, 2, 3) = 0.0f;
      }
      break;
    }
  }
  if (ok) {
    flags_ &= ~kSingular;
  } else {
    flags_ |= kSingular;
    std::memcpy(out, kIdentity, sizeof kIdentity);
  }
}

void MesaMatrix::analyse() {
  if (flags_ & kDirtyType) {
    if (flags_ & kDirtyFlags)
      analyse_from_scratch();
    else
      analyse_from_flags();
  }
  if (flags_ & kDirtyInverse) {
    invert();
    flags_ &= ~kDirtyInverse;
  }
  flags_ &= ~(kDirtyFlags | kDirtyType);
}

MesaMatrix MesaMatrix::product(const MesaMatrix& a, const MesaMatrix& b) {
  MesaMatrix d;
  d.flags_ = a.flags_ | b.flags_ | kDirtyType | kDirtyInverse;
  if (only_flags(d.flags_, kFlags3D))
    matmul34(d.m_.m.data(), a.m_.m.data(), b.m_.m.data());
  else
    matmul4(d.m_.m.data(), a.m_.m.data(), b.m_.m.data());
  return d;
}

// ---- Spec matrices ------------------------------------------------------------------------

Mat4d multiply(const Mat4d& a, const Mat4d& b) {
  Mat4d p;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      p.at(i, j) = a.at(i, 0) * b.at(0, j) + a.at(i, 1) * b.at(1, j) + a.at(i, 2) * b.at(2, j) +
                   a.at(i, 3) * b.at(3, j);
  return p;
}

bool invert(const Mat4d& a, Mat4d* out) {
  const auto& m = a.m;
  double inv[16];
  inv[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] + m[9] * m[7] * m[14] + m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
  inv[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] - m[8] * m[7] * m[14] - m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
  inv[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] + m[8] * m[7] * m[13] + m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
  inv[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] - m[8] * m[6] * m[13] - m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
  inv[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] - m[9] * m[3] * m[14] - m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
  inv[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] + m[8] * m[3] * m[14] + m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
  inv[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] - m[8] * m[3] * m[13] - m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
  inv[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] + m[8] * m[2] * m[13] + m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
  inv[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] + m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
  inv[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] - m[4] * m[3] * m[14] - m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
  inv[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] + m[4] * m[3] * m[13] + m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
  inv[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] - m[4] * m[2] * m[13] - m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
  inv[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] - m[5] * m[3] * m[10] - m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
  inv[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] + m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
  inv[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] - m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
  inv[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] + m[8] * m[1] * m[6] - m[8] * m[2] * m[5];
  const double det = m[0] * inv[0] + m[1] * inv[4] + m[2] * inv[8] + m[3] * inv[12];
  if (det == 0.0 || !std::isfinite(det)) return false;
  for (int i = 0; i < 16; ++i) out->m[i] = inv[i] / det;
  return true;
}

namespace {

// sin and cos of an angle in degrees, exact at multiples of 30 and 45 degrees where the
// double-precision library is not (cos 90 is 6e-17 in double, 0 in the spec).
void sincos_degrees(double deg, double* s, double* c) {
  const double rad = deg * (std::numbers::pi / 180.0);
  *s = std::sin(rad);
  *c = std::cos(rad);
  double r = std::fmod(deg, 360.0);
  if (r < 0) r += 360.0;
  // Where sin or cos is 0, +-1 or +-1/2 the exact value replaces the library's rounding.
  if (r == 0) { *s = 0; *c = 1; }
  if (r == 90) { *s = 1; *c = 0; }
  if (r == 180) { *s = 0; *c = -1; }
  if (r == 270) { *s = -1; *c = 0; }
  if (r == 30 || r == 150) *s = 0.5;
  if (r == 210 || r == 330) *s = -0.5;
  if (r == 60 || r == 300) *c = 0.5;
  if (r == 120 || r == 240) *c = -0.5;
}

}  // namespace

void SpecMatrix::load(const double m[16]) {
  for (int i = 0; i < 16; ++i) m_.m[i] = m[i];
}

void SpecMatrix::multiply(const double m[16]) {
  Mat4d b;
  for (int i = 0; i < 16; ++i) b.m[i] = m[i];
  m_ = fl::raster::multiply(m_, b);
}

void SpecMatrix::rotate(double angle, double x, double y, double z) {
  const double mag = std::sqrt(x * x + y * y + z * z);
  if (mag == 0.0) return;  // the spec leaves a zero axis undefined; no rotation, as Mesa
  x /= mag;
  y /= mag;
  z /= mag;
  double s, c;
  sincos_degrees(angle, &s, &c);
  // R = u u^T + cos(a) (I - u u^T) + sin(a) S (GL 2.1 2.11.2)
  const double u[3] = {x, y, z};
  const double S[3][3] = {{0, -z, y}, {z, 0, -x}, {-y, x, 0}};
  Mat4d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      R.at(i, j) = u[i] * u[j] + c * ((i == j ? 1.0 : 0.0) - u[i] * u[j]) + s * S[i][j];
  m_ = fl::raster::multiply(m_, R);
}

void SpecMatrix::translate(double x, double y, double z) {
  Mat4d T;
  T.at(0, 3) = x;
  T.at(1, 3) = y;
  T.at(2, 3) = z;
  m_ = fl::raster::multiply(m_, T);
}

void SpecMatrix::scale(double x, double y, double z) {
  Mat4d S;
  S.at(0, 0) = x;
  S.at(1, 1) = y;
  S.at(2, 2) = z;
  m_ = fl::raster::multiply(m_, S);
}

void SpecMatrix::frustum(double l, double r, double b, double t, double n, double f) {
  Mat4d F{};
  F.m.fill(0.0);
  F.at(0, 0) = 2 * n / (r - l);
  F.at(0, 2) = (r + l) / (r - l);
  F.at(1, 1) = 2 * n / (t - b);
  F.at(1, 2) = (t + b) / (t - b);
  F.at(2, 2) = -(f + n) / (f - n);
  F.at(2, 3) = -2 * f * n / (f - n);
  F.at(3, 2) = -1;
  m_ = fl::raster::multiply(m_, F);
}

void SpecMatrix::ortho(double l, double r, double b, double t, double n, double f) {
  Mat4d O;
  O.at(0, 0) = 2 / (r - l);
  O.at(0, 3) = -(r + l) / (r - l);
  O.at(1, 1) = 2 / (t - b);
  O.at(1, 3) = -(t + b) / (t - b);
  O.at(2, 2) = -2 / (f - n);
  O.at(2, 3) = -(f + n) / (f - n);
  m_ = fl::raster::multiply(m_, O);
}

SpecMatrix SpecMatrix::product(const SpecMatrix& a, const SpecMatrix& b) {
  SpecMatrix p;
  p.m_ = fl::raster::multiply(a.m_, b.m_);
  return p;
}

template <class M>
GLError MatrixStack<M>::push() {
  if (depth() >= max_depth_) return GLError::StackOverflow;
  if constexpr (requires(M& m) { m.analyse(); }) top_.analyse();  // _math_matrix_push_copy
  stack_.push_back(top_);
  return GLError::NoError;
}

template <class M>
GLError MatrixStack<M>::pop() {
  if (stack_.empty()) return GLError::StackUnderflow;
  top_ = stack_.back();
  stack_.pop_back();
  return GLError::NoError;
}

template class MatrixStack<MesaMatrix>;
template class MatrixStack<SpecMatrix>;

}  // namespace fl::raster
