// Degenerate input: what each mode gives where a vector has zero length, a value leaves float's
// range, or NaN meets an operation. The float mode follows the references' rules (mesa_ops.h), the
// spec mode the documented zero-vector rule (vecmath.h normalised) and attenuation rule
// (equation.cpp), and spec_conditions names the vertices where the two cannot agree.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>

#include "fixedlight/lighting/derive.h"
#include "fixedlight/lighting/equation.h"
#include "fixedlight/lighting/spec_conditions.h"

using namespace fl;
using namespace fl::lighting;

namespace {

struct Vertex {
  Vec4d position{0, 0, 0, 1};
  Vec3d normal{0, 0, 1};
};

template <Arithmetic A>
LitColor<Scalar<A>> light_one(const LightingState& s, const Vertex& v, const BatchTraits& traits = {}) {
  using T = Scalar<A>;
  ModelviewForLighting<T> mv;  // identity
  const auto d = derive<A>(s, mv, traits);
  LightingInput<T> in;
  in.position = cast4<T>(v.position);
  in.normal = cast3<T>(v.normal);
  LitColor<T> out;
  light_vertices<A>(d, std::span<const LightingInput<T>>(&in, 1), {}, std::span<LitColor<T>>(&out, 1));
  return out;
}

uint32_t conditions(const LightingState& s, const Vertex& v) {
  ModelviewForLighting<double> mv;
  const auto d = derive<Arithmetic::Spec>(s, mv);
  LightingInput<double> in;
  in.position = v.position;
  in.normal = v.normal;
  return spec_conditions(d, {}, in);
}

// One light with ambient 0.25, diffuse and specular 1, scene ambient 0.2 x material ambient 0.2.
LightingState one_light(Vec4d position_eye) {
  LightingState s;
  s.lighting_enabled = true;
  s.lights[0].enabled = true;
  s.lights[0].ambient = {0.25f, 0.25f, 0.25f, 1.0f};
  s.lights[0].diffuse = {1, 1, 1, 1};
  s.lights[0].specular = {1, 1, 1, 1};
  s.lights[0].position_eye = position_eye;
  s.material[kFront].specular = {1, 1, 1, 1};
  s.material[kFront].shininess = 20.0f;
  return s;
}

constexpr double kAmbientOnly = 0.2 * 0.2 + 0.25 * 0.2;  // scene ambient + the light's ambient term

bool finite(const Vec4d& c) { return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w); }

}  // namespace

TEST_CASE("spec mode: a zero normal under GL_NORMALIZE has no direction, so no diffuse or specular term",
          "[lighting][degenerate]") {
  LightingState s = one_light({0.3, 0.4, 1.0, 0.0});
  s.normalize = true;
  const Vertex v{{0, 0, 0, 1}, {0, 0, 0}};
  const auto c = light_one<Arithmetic::Spec>(s, v);
  REQUIRE(finite(c.primary[kFront]));
  CHECK(c.primary[kFront].x == Approx(kAmbientOnly).epsilon(1e-7));
  CHECK(conditions(s, v) == kUndefinedDirection);
  // The float mode gives the references' answer, also ambient only (MAX turns NaN into 0).
  const auto f = light_one<Arithmetic::Float>(s, v);
  CHECK(f.primary[kFront].x == Approx(kAmbientOnly).epsilon(1e-6));
}

TEST_CASE("spec mode: a light exactly at the vertex gives a finite, documented colour", "[lighting][degenerate]") {
  LightingState s = one_light({0, 0, 0, 1});
  const Vertex v{};
  SECTION("constant attenuation: VP = 0, the ambient term only") {
    const auto c = light_one<Arithmetic::Spec>(s, v);
    REQUIRE(finite(c.primary[kFront]));
    CHECK(c.primary[kFront].x == Approx(kAmbientOnly).epsilon(1e-7));
  }
  SECTION("quadratic attenuation only: unboundedly bright, a zero light ambient stays 0") {
    s.lights[0].constant_attenuation = 0.0f;
    s.lights[0].quadratic_attenuation = 1.0f;
    s.lights[0].ambient = {0, 0, 0, 1};
    const auto c = light_one<Arithmetic::Spec>(s, v);
    REQUIRE(finite(c.primary[kFront]));
    CHECK(c.primary[kFront].x == Approx(0.2 * 0.2).epsilon(1e-7));
  }
  SECTION("a spot: the cosine is 0, outside a 30-degree cone") {
    s.lights[0].spot_cutoff = 30.0f;
    const auto c = light_one<Arithmetic::Spec>(s, v);
    CHECK(c.primary[kFront].x == Approx(0.2 * 0.2).epsilon(1e-7));
  }
  CHECK(conditions(s, v) & kUndefinedDirection);
}

TEST_CASE("float mode: NaN meets MAX, the LIT gate and pow as the references compute them", "[lighting][degenerate]") {
  LightingState s = one_light({0, 0, 0, 1});  // at the vertex: VP and every dot product are NaN
  const Vertex v{};
  SECTION("shininess 0, no attenuation: MAX(0, NaN) is 0 on both drivers, the colour is finite") {
    s.material[kFront].shininess = 0.0f;
    const auto f = light_one<Arithmetic::Float>(s, v);
    CHECK(f.primary[kFront].x == Approx(kAmbientOnly).epsilon(1e-6));
  }
  SECTION("a spot at the vertex: powf(NaN) is NaN (softpipe), lp_build_pow gives 0 (llvmpipe)") {
    s.lights[0].spot_cutoff = 30.0f;
    s.lights[0].spot_exponent = 2.0f;
    const auto tgsi = light_one<Arithmetic::Float>(s, v);
    CHECK(std::isnan(tgsi.primary[kFront].x));
    BatchTraits lp;
    lp.gallivm = true;
    const auto gallivm = light_one<Arithmetic::Float>(s, v, lp);
    CHECK(gallivm.primary[kFront].x == Approx(0.2 * 0.2).epsilon(1e-6));
    BatchTraits nan_only;
    nan_only.gallivm_nan = true;  // softpipe's order, llvmpipe's NaN answers
    const auto mixed = light_one<Arithmetic::Float>(s, v, nan_only);
    CHECK(mixed.primary[kFront].x == gallivm.primary[kFront].x);
  }
}

TEST_CASE("spec_conditions names inputs beyond float's range and nothing ordinary", "[lighting][degenerate]") {
  LightingState s = one_light({0.3, 0.4, 1.0, 0.0});
  s.normalize = true;
  CHECK(conditions(s, {{0, 0, 0, 1}, {0, 0, 1}}) == 0);
  CHECK(conditions(s, {{0, 0, 0, 1}, {1e-40, 0, 0}}) == kNormalOutsideFloatRange);
  CHECK(conditions(s, {{0, 0, 0, 1}, {0, 1e-20, 1e-20}}) == kNormalOutsideFloatRange);
  CHECK(conditions(s, {{0, 0, 0, 1}, {1e20, 0, 0}}) == kNormalOutsideFloatRange);
  CHECK(conditions(s, {{0, 0, 0, 1}, {1e-18, 0, 0}}) == 0);  // squared 1e-36: a normal float
  s.normalize = false;
  CHECK(conditions(s, {{0, 0, 0, 1}, {1e-40, 0, 0}}) == 0);  // not normalised: nothing is lost
  LightingState far = one_light({1e20, 1e20, 1e20, 1.0});
  CHECK(conditions(far, {}) == kLightDistanceOverflows);
  LightingState near = one_light({1e18, 0, 0, 1.0});
  CHECK(conditions(near, {}) == 0);
  // A zero half vector: a directional light straight behind, infinite viewer, normal towards it.
  LightingState behind = one_light({0, 0, -1, 0});
  CHECK(conditions(behind, {{0, 0, 0, 1}, {0, 0, -1}}) == kUndefinedDirection);
  CHECK(conditions(behind, {{0, 0, 0, 1}, {0, 0, 1}}) == 0);  // unlit: its half vector is not needed
  CHECK(spec_condition_from_name(spec_condition_name(kLightDistanceOverflows)) == kLightDistanceOverflows);
}
