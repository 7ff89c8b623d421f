// Hand-computed expectations for each term of the GL lighting equation (GL 2.1 section 2.14.1),
// independent of OSMesa. Every case runs in both arithmetic modes: the spec mode must agree to
// 1e-12, the float mode to a few float ulps.
#include <GL/gl.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "fixedlight/lighting/derive.h"
#include "fixedlight/lighting/equation.h"

using namespace fl;
using namespace fl::lighting;

namespace {

struct Probe {
  Vec4d position{0, 0, 0, 1};
  Vec3d normal{0, 0, 1};
  Vec4f color{1, 1, 1, 1};
  Mat4d modelview = Mat4d::identity();
  bool length_preserving = true;
};

template <Arithmetic A>
LitColor<Scalar<A>> light_one(const LightingState& s, const Probe& p) {
  using T = Scalar<A>;
  ModelviewForLighting<T> mv;
  mv.eye_from_object = cast_mat<T>(p.modelview);
  // The tests use diagonal or identity modelviews, whose inverse is exact.
  Mat4d inv = Mat4d::identity();
  for (int i = 0; i < 3; ++i) inv.at(i, i) = 1.0 / p.modelview.at(i, i);
  mv.object_from_eye = cast_mat<T>(inv);
  mv.length_preserving = p.length_preserving;
  const auto d = derive<A>(s, mv);
  LightingInput<T> in;
  in.position = cast4<T>(p.position);
  in.normal = cast3<T>(p.normal);
  in.color = p.color;
  LitColor<T> out;
  light_vertices<A>(d, std::span<const LightingInput<T>>(&in, 1), {}, std::span<LitColor<T>>(&out, 1));
  return out;
}

template <class T>
void check_color(const Vec4<T>& got, const Vec4d& want, double tol) {
  INFO("got " << got << " want " << want);
  for (int i = 0; i < 4; ++i) CHECK(std::abs(double(got[i]) - want[i]) <= tol * std::max(1.0, std::abs(want[i])));
}

// Runs the same expectation in both modes.
void expect_front(const LightingState& s, const Probe& p, const Vec4d& primary,
                  const Vec4d& secondary = {0, 0, 0, 1}) {
  SECTION("spec") {
    const auto c = light_one<Arithmetic::Spec>(s, p);
    check_color(c.primary[kFront], primary, 1e-12);
    check_color(c.secondary[kFront], secondary, 1e-12);
  }
  SECTION("float") {
    const auto c = light_one<Arithmetic::Float>(s, p);
    check_color(c.primary[kFront], primary, 4e-7);
    check_color(c.secondary[kFront], secondary, 4e-7);
  }
}

LightingState lit_state() {
  LightingState s;
  s.lighting_enabled = true;
  s.model.ambient = {0, 0, 0, 1};
  for (auto& m : s.material) {
    m.ambient = {0, 0, 0, 1};
    m.diffuse = {0, 0, 0, 1};
  }
  return s;
}

void set_light_position(LightingState& s, int i, Vec4f p) {
  const float v[4] = {p.x, p.y, p.z, p.w};
  REQUIRE(light_fv<double>(s, GL_LIGHT0 + i, GL_POSITION, v, Mat4d::identity()) == GLError::NoError);
}

}  // namespace

TEST_CASE("emission alone is the colour, with the diffuse alpha", "[lighting][terms]") {
  auto s = lit_state();
  s.material[kFront].emission = {0.3f, 0.2f, 0.1f, 0.9f};
  s.material[kFront].diffuse.w = 0.5f;
  expect_front(s, {}, {0.3f, 0.2f, 0.1f, 0.5f});
}

TEST_CASE("scene ambient multiplies the material ambient", "[lighting][terms]") {
  auto s = lit_state();
  s.model.ambient = {0.5f, 0.25f, 1.0f, 1.0f};
  s.material[kFront].ambient = {0.5f, 0.5f, 0.25f, 1.0f};
  expect_front(s, {}, {0.25, 0.125, 0.25, 1.0});
}

TEST_CASE("light ambient, diffuse by the cosine, no specular without a specular colour", "[lighting][terms]") {
  auto s = lit_state();
  s.lights[0].enabled = true;
  s.lights[0].ambient = {0.25f, 0.25f, 0.25f, 1.0f};
  s.material[kFront].ambient = {1.0f, 0.5f, 0.0f, 1.0f};
  s.material[kFront].diffuse = {0.5f, 1.0f, 0.25f, 1.0f};
  // Directional light at (3, 0, 4): n.VP = 4/5.
  set_light_position(s, 0, {3.0f, 0.0f, 4.0f, 0.0f});
  expect_front(s, {}, {0.25 + 0.5 * 0.8, 0.125 + 0.8, 0.0 + 0.25 * 0.8, 1.0});
}

TEST_CASE("specular: (n.h)^shininess with the infinite viewer's half vector", "[lighting][terms]") {
  auto s = lit_state();
  s.lights[0].enabled = true;
  s.material[kFront].specular = {1.0f, 0.5f, 0.25f, 1.0f};
  s.material[kFront].shininess = 10.0f;
  set_light_position(s, 0, {1.0f, 0.0f, 1.0f, 0.0f});  // 45 degrees: h is at 22.5 degrees
  const double f = std::pow(std::cos(M_PI / 8), 10.0);
  expect_front(s, {}, {f, 0.5 * f, 0.25 * f, 1.0});
}

TEST_CASE("specular is gated on n.VP > 0, not on n.h > 0", "[lighting][terms][peer4]") {
  auto s = lit_state();
  s.lights[0].enabled = true;
  s.material[kFront].specular = {1, 1, 1, 1};
  s.material[kFront].shininess = 1.0f;
  // Light slightly behind the surface: n.VP < 0 but n.h > 0.
  set_light_position(s, 0, {1.0f, 0.0f, -0.1f, 0.0f});
  expect_front(s, {}, {0, 0, 0, 1});
}

TEST_CASE("separate specular puts the specular term in the secondary colour", "[lighting][terms]") {
  auto s = lit_state();
  s.model.separate_specular = true;
  s.lights[0].enabled = true;
  s.material[kFront].diffuse = {0.5f, 0.5f, 0.5f, 1.0f};
  s.material[kFront].specular = {0.25f, 0.25f, 0.25f, 1.0f};
  s.material[kFront].shininess = 5.0f;
  // Light along the normal: n.VP = 1, h = n.
  expect_front(s, {}, {0.5, 0.5, 0.5, 1.0}, {0.25, 0.25, 0.25, 1.0});
}

TEST_CASE("distance attenuation 1/(c + l d + q d^2) scales every term", "[lighting][terms]") {
  auto s = lit_state();
  Light& L = s.lights[0];
  L.enabled = true;
  L.ambient = {0.3f, 0.3f, 0.3f, 1.0f};
  s.material[kFront].ambient = {1, 1, 1, 1};
  s.material[kFront].diffuse = {1, 1, 1, 1};
  L.constant_attenuation = 1.0f;
  L.linear_attenuation = 0.5f;
  L.quadratic_attenuation = 0.25f;
  set_light_position(s, 0, {0.0f, 0.0f, 2.0f, 1.0f});  // d = 2: att = 1/(1 + 1 + 1)
  const double want = (double(0.3f) + 1.0) / 3.0;
  expect_front(s, {}, {want, want, want, 1.0});
}

TEST_CASE("attenuation never applies to directional lights", "[lighting][terms][peer8]") {
  auto s = lit_state();
  Light& L = s.lights[0];
  L.enabled = true;
  s.material[kFront].diffuse = {1, 1, 1, 1};
  L.linear_attenuation = 4.0f;
  L.quadratic_attenuation = 4.0f;
  set_light_position(s, 0, {0.0f, 0.0f, 1000.0f, 0.0f});
  expect_front(s, {}, {1, 1, 1, 1});
}

TEST_CASE("spotlight: (cos)^exponent inside the cone, zero outside, on the ambient term too", "[lighting][terms][peer2]") {
  auto s = lit_state();
  Light& L = s.lights[0];
  L.enabled = true;
  L.ambient = {0.2f, 0.2f, 0.2f, 1.0f};
  L.spot_cutoff = 30.0f;
  L.spot_exponent = 2.0f;
  s.material[kFront].ambient = {1, 1, 1, 1};
  s.material[kFront].diffuse = {1, 1, 1, 1};
  set_light_position(s, 0, {0.0f, 0.0f, 2.0f, 1.0f});
  const float dir[3] = {0.0f, 0.0f, -1.0f};
  REQUIRE(light_fv<double>(s, GL_LIGHT0, GL_SPOT_DIRECTION, dir, Mat4d::identity()) == GLError::NoError);
  SECTION("on the axis") {
    Probe p;
    const double v = double(0.2f) + 1.0;
    expect_front(s, p, {v, v, v, 1.0});
  }
  SECTION("inside, 26.57 degrees off the axis") {
    Probe p;
    p.position = {1, 0, 0, 1};
    const double c = 2.0 / std::sqrt(5.0);  // cos of the angle at the light
    const double ndotvp = 2.0 / std::sqrt(5.0);
    const double v = c * c * (double(0.2f) + ndotvp);
    expect_front(s, p, {v, v, v, 1.0});
  }
  SECTION("outside: even the ambient term is gone") {
    Probe p;
    p.position = {2, 0, 0, 1};  // 45 degrees
    expect_front(s, p, {0, 0, 0, 1});
  }
}

TEST_CASE("the spot factor applies to directional lights too", "[lighting][terms][peer1]") {
  auto s = lit_state();
  Light& L = s.lights[0];
  L.enabled = true;
  L.spot_cutoff = 30.0f;
  L.spot_exponent = 1.0f;
  s.material[kFront].diffuse = {1, 1, 1, 1};
  set_light_position(s, 0, {0.0f, 0.0f, 1.0f, 0.0f});
  SECTION("direction inside the cone") {
    const float dir[3] = {0.0f, 0.0f, -1.0f};
    REQUIRE(light_fv<double>(s, GL_LIGHT0, GL_SPOT_DIRECTION, dir, Mat4d::identity()) == GLError::NoError);
    expect_front(s, {}, {1, 1, 1, 1});
  }
  SECTION("direction outside the cone") {
    const float dir[3] = {1.0f, 0.0f, -1.0f};  // 45 degrees off: cos 0.707 < cos 30
    REQUIRE(light_fv<double>(s, GL_LIGHT0, GL_SPOT_DIRECTION, dir, Mat4d::identity()) == GLError::NoError);
    expect_front(s, {}, {0, 0, 0, 1});
  }
}

TEST_CASE("an unnormalised spot direction is normalised", "[lighting][terms][peer6]") {
  auto s = lit_state();
  Light& L = s.lights[0];
  L.enabled = true;
  L.spot_cutoff = 45.0f;
  L.spot_exponent = 4.0f;
  s.material[kFront].diffuse = {1, 1, 1, 1};
  set_light_position(s, 0, {0.0f, 0.0f, 1.0f, 0.0f});
  const float dir[3] = {0.0f, 0.0f, -3.0f};
  REQUIRE(light_fv<double>(s, GL_LIGHT0, GL_SPOT_DIRECTION, dir, Mat4d::identity()) == GLError::NoError);
  expect_front(s, {}, {1, 1, 1, 1});  // unnormalised it would be 3^4 = 81
}

TEST_CASE("local viewer: the half vector uses the direction to the eye", "[lighting][terms][peer7]") {
  auto s = lit_state();
  s.model.local_viewer = true;
  s.lights[0].enabled = true;
  s.material[kFront].specular = {1, 1, 1, 1};
  s.material[kFront].shininess = 1.0f;
  set_light_position(s, 0, {0.0f, 0.0f, 1.0f, 0.0f});
  Probe p;
  p.position = {1, 2, -2, 1};  // eye direction from V: (-1, -2, 2)/3
  const Vec3d ve{-1.0 / 3, -2.0 / 3, 2.0 / 3};
  const Vec3d h{ve.x, ve.y, ve.z + 1.0};
  const double ndoth = h.z / std::sqrt(dot(h, h));
  expect_front(s, p, {ndoth, ndoth, ndoth, 1.0});
}

TEST_CASE("two-sided lighting lights the back with -n and the back material", "[lighting][terms][peer5]") {
  auto s = lit_state();
  s.model.two_side = true;
  s.lights[0].enabled = true;
  s.material[kFront].diffuse = {1, 0, 0, 1};
  s.material[kBack].diffuse = {0, 1, 0, 0.5f};
  set_light_position(s, 0, {0.0f, 0.0f, -1.0f, 0.0f});  // behind the front face
  for (auto mode : {0, 1}) {
    if (mode == 0) {
      const auto c = light_one<Arithmetic::Spec>(s, {});
      check_color(c.primary[kFront], {0, 0, 0, 1}, 1e-12);
      check_color(c.primary[kBack], {0, 1, 0, 0.5}, 1e-12);
    } else {
      const auto c = light_one<Arithmetic::Float>(s, {});
      check_color(c.primary[kFront], {0, 0, 0, 1}, 1e-7);
      check_color(c.primary[kBack], {0, 1, 0, 0.5}, 1e-7);
    }
  }
}

TEST_CASE("GL_NORMALIZE makes a long normal unit; without it the length scales diffuse", "[lighting][terms]") {
  auto s = lit_state();
  s.lights[0].enabled = true;
  s.material[kFront].diffuse = {0.25f, 0.25f, 0.25f, 1.0f};
  set_light_position(s, 0, {0.0f, 0.0f, 1.0f, 0.0f});
  Probe p;
  p.normal = {0, 0, 2};
  SECTION("off") { expect_front(s, p, {0.5, 0.5, 0.5, 1.0}); }
  SECTION("on") {
    s.normalize = true;
    expect_front(s, p, {0.25, 0.25, 0.25, 1.0});
  }
}

TEST_CASE("GL_RESCALE_NORMAL undoes a uniform modelview scale", "[lighting][terms]") {
  auto s = lit_state();
  s.lights[0].enabled = true;
  s.material[kFront].diffuse = {1, 1, 1, 1};
  set_light_position(s, 0, {0.0f, 0.0f, 1.0f, 0.0f});
  Probe p;
  for (int i = 0; i < 3; ++i) p.modelview.at(i, i) = 4.0;  // normals shrink by 4
  p.length_preserving = false;
  SECTION("off") { expect_front(s, p, {0.25, 0.25, 0.25, 1.0}); }
  SECTION("on") {
    s.rescale_normal = true;
    expect_front(s, p, {1, 1, 1, 1});
  }
}

TEST_CASE("colour material takes the diffuse colour from the vertex colour", "[lighting][terms]") {
  auto s = lit_state();
  s.lights[0].enabled = true;
  s.material[kFront].diffuse = {1, 1, 1, 1};
  GLError e;
  s.color_material.tracked = color_material_mask(GL_FRONT, GL_DIFFUSE, &e);
  s.color_material.enabled = true;
  Probe p;
  p.color = {0.25f, 0.5f, 0.75f, 0.5f};
  expect_front(s, p, {0.25, 0.5, 0.75, 0.5});
}

TEST_CASE("several lights add up, in any order", "[lighting][terms]") {
  auto s = lit_state();
  s.material[kFront].diffuse = {1, 1, 1, 1};
  for (int i : {0, 3, 7}) {
    s.lights[i].enabled = true;
    s.lights[i].diffuse = {0.125f, 0.25f, 0.0625f, 1.0f};
    set_light_position(s, i, {0.0f, 0.0f, 1.0f, 0.0f});
  }
  expect_front(s, {}, {0.375, 0.75, 0.1875, 1.0});
}

TEST_CASE("lighting disabled passes the current colour through", "[lighting][terms]") {
  LightingState s;
  Probe p;
  p.color = {0.1f, 0.2f, 0.3f, 0.4f};
  expect_front(s, p, {0.1f, 0.2f, 0.3f, 0.4f});
}

TEST_CASE("spec mode's scaled length and unit vector: the plain formulas' bits where those are finite, finite where they overflow",
          "[lighting][spec]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ex(-150, 150);
  for (int i = 0; i < 100000; ++i) {
    const double s = std::ldexp(1.0, ex(rng));
    const fl::Vec3d v{u(rng) * s, u(rng) * s, u(rng) * s};
    const double plain = fl::length(v);
    REQUIRE(fl::normalised(v).length == plain);
    const fl::Vec3d p = v * (1.0 / plain), q = fl::normalised(v).unit;
    REQUIRE((p.x == q.x && p.y == q.y && p.z == q.z));
  }
  // Where the plain formulas overflow or underflow in the squares, the scaled ones stay exact.
  for (double s : {1e200, 1e300, 1e-200, 1e-310}) {
    const fl::Vec3d v{3.0 * s, 4.0 * s, 0.0};
    CHECK(fl::normalised(v).length == Approx(5.0 * s).epsilon(1e-15));
    const fl::Vec3d n = fl::normalised(v).unit;
    CHECK(n.x == Approx(0.6).epsilon(1e-15));
    CHECK(n.y == Approx(0.8).epsilon(1e-15));
    if (s > 1.0) CHECK(std::isinf(fl::length(v)));  // the plain formula: the squares overflow
    else CHECK(fl::length(v) == 0.0);                // or underflow to 0
  }
}
