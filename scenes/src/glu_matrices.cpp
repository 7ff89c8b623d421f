// GLU's viewing matrices. Keep each expression's operations, operand order and types: they are
// GLU 9.0.2's (doubles for gluPerspective; floats, with a double square root, for gluLookAt).
#include "glu_matrices.h"

#include <cmath>

namespace fl::scenes::detail {

namespace {

constexpr double kGluPi = 3.14159265358979323846;  // GLU's __glPi

// GLU's normalize(): float products and sum, the square root taken in double and rounded to
// float, each component divided by it; a zero vector is left as it is.
void normalize(float v[3]) {
  const float r = static_cast<float>(std::sqrt(static_cast<double>(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])));
  if (r == 0.0) return;
  v[0] /= r;
  v[1] /= r;
  v[2] /= r;
}

void cross(const float a[3], const float b[3], float out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

std::optional<std::array<double, 16>> glu_perspective_matrix(double fovy, double aspect, double z_near, double z_far) {
  const double radians = fovy / 2 * kGluPi / 180;
  const double delta_z = z_far - z_near;
  const double sine = std::sin(radians);
  if (delta_z == 0 || sine == 0 || aspect == 0) return std::nullopt;
  const double cotangent = std::cos(radians) / sine;
  std::array<double, 16> m{};  // m[column * 4 + row]
  m[0] = m[5] = m[10] = m[15] = 1;
  m[0] = cotangent / aspect;
  m[5] = cotangent;
  m[10] = -(z_far + z_near) / delta_z;
  m[11] = -1;
  m[14] = -2 * z_near * z_far / delta_z;
  m[15] = 0;
  return m;
}

std::array<float, 16> glu_look_at_matrix(double eyex, double eyey, double eyez, double centerx, double centery,
                                         double centerz, double upx, double upy, double upz) {
  // The differences are taken in double and stored as float, as GLU's float arrays take them.
  float forward[3] = {static_cast<float>(centerx - eyex), static_cast<float>(centery - eyey),
                      static_cast<float>(centerz - eyez)};
  float up[3] = {static_cast<float>(upx), static_cast<float>(upy), static_cast<float>(upz)};
  float side[3];
  normalize(forward);
  cross(forward, up, side);  // side = forward x up
  normalize(side);
  cross(side, forward, up);  // up = side x forward
  std::array<float, 16> m{};
  m[0] = m[5] = m[10] = m[15] = 1;
  m[0] = side[0];
  m[4] = side[1];
  m[8] = side[2];
  m[1] = up[0];
  m[5] = up[1];
  m[9] = up[2];
  m[2] = -forward[0];
  m[6] = -forward[1];
  m[10] = -forward[2];
  return m;
}

}  // namespace fl::scenes::detail
