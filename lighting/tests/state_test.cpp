// The lighting state: GL's defaults (GL 2.1 tables 6.9-6.11), error semantics (an invalid call
// changes nothing), queries, and colour-material tracking.
#include <GL/gl.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "fixedlight/lighting/state.h"

using namespace fl;
using namespace fl::lighting;

namespace {

const Mat4d kIdentity = Mat4d::identity();

Vec4f get4(GLError (*get)(const LightingState&, uint32_t, uint32_t, std::span<float, 4>), const LightingState& s,
           uint32_t a, uint32_t b) {
  float out[4] = {-7, -7, -7, -7};
  REQUIRE(get(s, a, b, std::span<float, 4>(out, 4)) == GLError::NoError);
  return {out[0], out[1], out[2], out[3]};
}

}  // namespace

TEST_CASE("defaults follow the GL 2.1 state tables", "[lighting][state]") {
  const LightingState s;
  CHECK_FALSE(s.lighting_enabled);
  CHECK(get4(get_light_fv, s, GL_LIGHT0, GL_DIFFUSE) == Vec4f{1, 1, 1, 1});
  CHECK(get4(get_light_fv, s, GL_LIGHT0, GL_SPECULAR) == Vec4f{1, 1, 1, 1});
  CHECK(get4(get_light_fv, s, GL_LIGHT3, GL_DIFFUSE) == Vec4f{0, 0, 0, 1});
  CHECK(get4(get_light_fv, s, GL_LIGHT7, GL_AMBIENT) == Vec4f{0, 0, 0, 1});
  CHECK(get4(get_light_fv, s, GL_LIGHT1, GL_POSITION) == Vec4f{0, 0, 1, 0});
  const Vec4f dir = get4(get_light_fv, s, GL_LIGHT1, GL_SPOT_DIRECTION);
  CHECK(dir.xyz() == Vec3f{0, 0, -1});
  CHECK(get4(get_light_fv, s, GL_LIGHT0, GL_SPOT_CUTOFF).x == 180.0f);
  CHECK(get4(get_light_fv, s, GL_LIGHT0, GL_CONSTANT_ATTENUATION).x == 1.0f);
  CHECK(get4(get_material_fv, s, GL_FRONT, GL_AMBIENT) == Vec4f{0.2f, 0.2f, 0.2f, 1});
  CHECK(get4(get_material_fv, s, GL_BACK, GL_DIFFUSE) == Vec4f{0.8f, 0.8f, 0.8f, 1});
  CHECK(get4(get_material_fv, s, GL_FRONT, GL_SPECULAR) == Vec4f{0, 0, 0, 1});
  CHECK(get4(get_material_fv, s, GL_FRONT, GL_EMISSION) == Vec4f{0, 0, 0, 1});
  float amb[4];
  REQUIRE(get_light_model_fv(s, GL_LIGHT_MODEL_AMBIENT, std::span<float, 4>(amb, 4)) == GLError::NoError);
  CHECK(Vec4f{amb[0], amb[1], amb[2], amb[3]} == Vec4f{0.2f, 0.2f, 0.2f, 1});
  float cc[4];
  REQUIRE(get_light_model_fv(s, GL_LIGHT_MODEL_COLOR_CONTROL, std::span<float, 4>(cc, 4)) == GLError::NoError);
  CHECK(cc[0] == float(GL_SINGLE_COLOR));
  CHECK(s.color_material.face == GL_FRONT_AND_BACK);
  CHECK(s.color_material.mode == GL_AMBIENT_AND_DIFFUSE);
}

TEST_CASE("invalid lights, pnames and faces are GL_INVALID_ENUM and change nothing", "[lighting][errors]") {
  LightingState s;
  const LightingState before = s;
  const float v[4] = {0.5f, 0.5f, 0.5f, 1};
  CHECK(light_fv<double>(s, GL_LIGHT0 + 8, GL_AMBIENT, v, kIdentity) == GLError::InvalidEnum);
  CHECK(light_fv<double>(s, GL_LIGHT0 - 1, GL_AMBIENT, v, kIdentity) == GLError::InvalidEnum);
  CHECK(light_fv<double>(s, GL_LIGHT0, GL_SHININESS, v, kIdentity) == GLError::InvalidEnum);
  CHECK(light_model_fv(s, GL_AMBIENT, v) == GLError::InvalidEnum);
  MaterialUpdate u;
  CHECK(material_fv(s, GL_LEFT, GL_AMBIENT, v, &u) == GLError::InvalidEnum);
  CHECK(material_fv(s, GL_FRONT, GL_POSITION, v, &u) == GLError::InvalidEnum);
  CHECK(color_material(s, GL_FRONT, GL_SHININESS, {1, 1, 1, 1}) == GLError::InvalidEnum);
  CHECK(color_material(s, GL_FRONT_LEFT, GL_DIFFUSE, {1, 1, 1, 1}) == GLError::InvalidEnum);
  const float bad_cc[1] = {float(GL_RGBA)};
  CHECK(light_model_fv(s, GL_LIGHT_MODEL_COLOR_CONTROL, bad_cc) == GLError::InvalidEnum);
  CHECK(s == before);
}

TEST_CASE("out-of-range values are GL_INVALID_VALUE and change nothing; the bounds are valid", "[lighting][errors]") {
  LightingState s;
  auto scalar = [&](uint32_t pname, float value) {
    const float v[4] = {value, 0, 0, 0};
    return light_fv<double>(s, GL_LIGHT2, pname, v, kIdentity);
  };
  const LightingState before = s;
  CHECK(scalar(GL_SPOT_EXPONENT, -0.001f) == GLError::InvalidValue);
  CHECK(scalar(GL_SPOT_EXPONENT, 128.001f) == GLError::InvalidValue);
  CHECK(scalar(GL_SPOT_CUTOFF, -1.0f) == GLError::InvalidValue);
  CHECK(scalar(GL_SPOT_CUTOFF, 90.001f) == GLError::InvalidValue);
  CHECK(scalar(GL_SPOT_CUTOFF, 179.0f) == GLError::InvalidValue);
  CHECK(scalar(GL_CONSTANT_ATTENUATION, -1e-6f) == GLError::InvalidValue);
  CHECK(scalar(GL_LINEAR_ATTENUATION, -1.0f) == GLError::InvalidValue);
  CHECK(scalar(GL_QUADRATIC_ATTENUATION, -2.0f) == GLError::InvalidValue);
  MaterialUpdate u;
  const float shine200[1] = {200.0f}, shine_neg[1] = {-1.0f};
  CHECK(material_fv(s, GL_FRONT, GL_SHININESS, shine200, &u) == GLError::InvalidValue);
  CHECK(material_fv(s, GL_FRONT, GL_SHININESS, shine_neg, &u) == GLError::InvalidValue);
  CHECK(s == before);
  // The boundaries themselves are accepted.
  CHECK(scalar(GL_SPOT_EXPONENT, 0.0f) == GLError::NoError);
  CHECK(scalar(GL_SPOT_EXPONENT, 128.0f) == GLError::NoError);
  CHECK(scalar(GL_SPOT_CUTOFF, 0.0f) == GLError::NoError);
  CHECK(scalar(GL_SPOT_CUTOFF, 90.0f) == GLError::NoError);
  CHECK(scalar(GL_SPOT_CUTOFF, 180.0f) == GLError::NoError);
  CHECK(scalar(GL_CONSTANT_ATTENUATION, 0.0f) == GLError::NoError);
  const float shine128[1] = {128.0f};
  CHECK(material_fv(s, GL_BACK, GL_SHININESS, shine128, &u) == GLError::NoError);
  apply_material(s.material, u);
  CHECK(s.material[kBack].shininess == 128.0f);
  CHECK(s.material[kFront].shininess == 0.0f);
}

TEST_CASE("GL_POSITION and GL_SPOT_DIRECTION are stored in eye coordinates", "[lighting][state]") {
  LightingState s;
  Mat4d mv = Mat4d::identity();
  mv.at(0, 3) = 1.0;  // translate x by 1
  mv.at(1, 1) = 2.0;  // scale y by 2
  const float pos[4] = {1, 1, 1, 1}, dir[4] = {0, 1, 0, 0};
  REQUIRE(light_fv<double>(s, GL_LIGHT0, GL_POSITION, pos, mv) == GLError::NoError);
  REQUIRE(light_fv<double>(s, GL_LIGHT0, GL_SPOT_DIRECTION, dir, mv) == GLError::NoError);
  CHECK(get4(get_light_fv, s, GL_LIGHT0, GL_POSITION) == Vec4f{2, 2, 1, 1});
  // The direction uses the upper 3x3 only: no translation, and it is not normalised.
  CHECK(get4(get_light_fv, s, GL_LIGHT0, GL_SPOT_DIRECTION).xyz() == Vec3f{0, 2, 0});
  // A directional light keeps w = 0 and ignores the translation.
  const float d[4] = {0, 0, 1, 0};
  REQUIRE(light_fv<double>(s, GL_LIGHT1, GL_POSITION, d, mv) == GLError::NoError);
  CHECK(get4(get_light_fv, s, GL_LIGHT1, GL_POSITION) == Vec4f{0, 0, 1, 0});
}

TEST_CASE("integer colours map (2c+1)/(2^32-1); integer positions convert directly", "[lighting][state]") {
  LightingState s;
  const int32_t full[4] = {2147483647, 0, -2147483647 - 1, 1073741823};
  REQUIRE(light_iv<double>(s, GL_LIGHT0, GL_AMBIENT, full, kIdentity) == GLError::NoError);
  const Vec4f a = get4(get_light_fv, s, GL_LIGHT0, GL_AMBIENT);
  CHECK(a.x == 1.0f);
  CHECK(a.y == float(1.0 / 4294967295.0));
  CHECK(a.z == -1.0f);
  CHECK(std::fabs(a.w - 0.5f) < 1e-7f);
  const int32_t p[4] = {3, -4, 5, 1};
  REQUIRE(light_iv<double>(s, GL_LIGHT0, GL_POSITION, p, kIdentity) == GLError::NoError);
  CHECK(get4(get_light_fv, s, GL_LIGHT0, GL_POSITION) == Vec4f{3, -4, 5, 1});
}

TEST_CASE("colour material copies the current colour and masks glMaterial on tracked properties",
          "[lighting][state]") {
  LightingState s;
  const Vec4f red{1, 0, 0, 1}, green{0, 1, 0, 1};
  REQUIRE(color_material(s, GL_FRONT, GL_DIFFUSE, red) == GLError::NoError);
  // Disabled: the material is untouched by glColorMaterial.
  CHECK(s.material[kFront].diffuse == Vec4f{0.8f, 0.8f, 0.8f, 1});
  // Enabling copies the current colour into the tracked property, and only there.
  REQUIRE(set_capability(s, GL_COLOR_MATERIAL, true, red));
  CHECK(s.material[kFront].diffuse == red);
  CHECK(s.material[kBack].diffuse == Vec4f{0.8f, 0.8f, 0.8f, 1});
  // Enabling it again changes nothing: no second copy (Mesa's enable.c returns early as well;
  // under its vbo defect the state can hold another value by then, random seed 1127).
  REQUIRE(set_capability(s, GL_COLOR_MATERIAL, true, green));
  CHECK(s.material[kFront].diffuse == red);
  CHECK(s.material[kFront].ambient == Vec4f{0.2f, 0.2f, 0.2f, 1});
  // glMaterial on the tracked property is ignored while enabled; the other face still applies.
  MaterialUpdate u;
  const float blue[4] = {0, 0, 1, 1};
  REQUIRE(material_fv(s, GL_FRONT_AND_BACK, GL_DIFFUSE, blue, &u) == GLError::NoError);
  apply_material(s.material, u);
  CHECK(s.material[kFront].diffuse == red);
  CHECK(s.material[kBack].diffuse == Vec4f{0, 0, 1, 1});
  // A new glColorMaterial while enabled copies at once.
  REQUIRE(color_material(s, GL_BACK, GL_AMBIENT_AND_DIFFUSE, green) == GLError::NoError);
  CHECK(s.material[kBack].ambient == green);
  CHECK(s.material[kBack].diffuse == green);
  // Naming the same face and mode again copies nothing (Mesa's _mesa_ColorMaterial returns early;
  // random seed 1127 met it after vbo's template copy had changed the tracked property).
  REQUIRE(color_material(s, GL_BACK, GL_AMBIENT_AND_DIFFUSE, red) == GLError::NoError);
  CHECK(s.material[kBack].diffuse == green);
  // Disabling keeps the last tracked values.
  REQUIRE(set_capability(s, GL_COLOR_MATERIAL, false, red));
  CHECK(s.material[kBack].diffuse == green);
}

TEST_CASE("only lighting capabilities are known to the lighting state", "[lighting][state]") {
  LightingState s;
  CHECK(set_capability(s, GL_LIGHT5, true, {}));
  CHECK(s.lights[5].enabled);
  CHECK(set_capability(s, GL_NORMALIZE, true, {}));
  CHECK(set_capability(s, GL_RESCALE_NORMAL, true, {}));
  CHECK_FALSE(set_capability(s, GL_DEPTH_TEST, true, {}));
  CHECK_FALSE(set_capability(s, GL_LIGHT0 + 8, true, {}));
  bool known = false;
  CHECK(is_capability_enabled(s, GL_NORMALIZE, &known));
  CHECK(known);
  is_capability_enabled(s, GL_FOG, &known);
  CHECK_FALSE(known);
}

TEST_CASE("parameter counts match what each pname reads", "[lighting][state]") {
  CHECK(light_param_count(GL_POSITION) == 4);
  CHECK(light_param_count(GL_SPOT_DIRECTION) == 3);
  CHECK(light_param_count(GL_SPOT_CUTOFF) == 1);
  CHECK(light_param_count(GL_SHININESS) == 0);
  CHECK(material_param_count(GL_SHININESS) == 1);
  CHECK(material_param_count(GL_COLOR_INDEXES) == 3);
  CHECK(material_param_count(GL_AMBIENT_AND_DIFFUSE) == 4);
  CHECK(light_model_param_count(GL_LIGHT_MODEL_AMBIENT) == 4);
  CHECK(light_model_param_count(GL_LIGHT_MODEL_TWO_SIDE) == 1);
}
