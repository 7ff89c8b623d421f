// Lighting state setters, validation and queries. Error semantics follow the GL 2.1 spec
// (section 2.14 and the error tables) as Mesa 22.3 implements them (src/mesa/main/light.c,
// src/mesa/vbo/vbo_exec_api.c:_mesa_Materialfv).
#include "fixedlight/lighting/state.h"

#include <GL/gl.h>

#include <cmath>

namespace fl::lighting {
namespace {

int light_index(uint32_t light) {
  const int64_t i = static_cast<int64_t>(light) - GL_LIGHT0;
  return (i >= 0 && i < kMaxLights) ? static_cast<int>(i) : -1;
}

// GL 2.1 table 2.9: a signed integer colour component c maps to (2c+1)/(2^32-1).
// Mesa's INT_TO_FLOAT evaluates 2.0F*c + 1.0F in float before the double scale.
template <class T>
float int_to_float_color(int32_t c) {
  if constexpr (std::is_same_v<T, float>) {
    const float twice_plus_one = 2.0f * static_cast<float>(c) + 1.0f;
    return static_cast<float>(static_cast<double>(twice_plus_one) * (1.0f / 4294967294.0));
  } else {
    return static_cast<float>((2.0 * static_cast<double>(c) + 1.0) / 4294967295.0);
  }
}

template <class T>
void int_colors(std::span<const int32_t> in, float out[4]) {
  for (int i = 0; i < 4; ++i) out[i] = int_to_float_color<T>(in[i]);
}

}  // namespace

std::array<Light, kMaxLights> LightingState::default_lights() {
  std::array<Light, kMaxLights> lights{};
  lights[0].diffuse = {1.0f, 1.0f, 1.0f, 1.0f};
  lights[0].specular = {1.0f, 1.0f, 1.0f, 1.0f};
  return lights;
}

ColorMaterial LightingState::default_color_material() {
  ColorMaterial cm;
  GLError ignored;
  cm.tracked = color_material_mask(cm.face, cm.mode, &ignored);
  return cm;
}

int light_param_count(uint32_t pname) {
  switch (pname) {
    case GL_AMBIENT: case GL_DIFFUSE: case GL_SPECULAR: case GL_POSITION: return 4;
    case GL_SPOT_DIRECTION: return 3;
    case GL_SPOT_EXPONENT: case GL_SPOT_CUTOFF: case GL_CONSTANT_ATTENUATION:
    case GL_LINEAR_ATTENUATION: case GL_QUADRATIC_ATTENUATION: return 1;
    default: return 0;
  }
}

int material_param_count(uint32_t pname) {
  switch (pname) {
    case GL_AMBIENT: case GL_DIFFUSE: case GL_SPECULAR: case GL_EMISSION:
    case GL_AMBIENT_AND_DIFFUSE: return 4;
    case GL_SHININESS: return 1;
    case GL_COLOR_INDEXES: return 3;
    default: return 0;
  }
}

int light_model_param_count(uint32_t pname) {
  switch (pname) {
    case GL_LIGHT_MODEL_AMBIENT: return 4;
    case GL_LIGHT_MODEL_LOCAL_VIEWER: case GL_LIGHT_MODEL_TWO_SIDE:
    case GL_LIGHT_MODEL_COLOR_CONTROL: return 1;
    default: return 0;
  }
}

template <class T>
GLError light_fv(LightingState& s, uint32_t light, uint32_t pname, std::span<const float> p,
                 const Mat4<T>& eye_from_object) {
  const int i = light_index(light);
  if (i < 0) return GLError::InvalidEnum;
  const int n = light_param_count(pname);
  if (n == 0) return GLError::InvalidEnum;
  if (static_cast<int>(p.size()) < n) return GLError::InvalidValue;  // caller bug; parser prevents it
  Light& L = s.lights[i];
  switch (pname) {
    case GL_AMBIENT: L.ambient = {p[0], p[1], p[2], p[3]}; break;
    case GL_DIFFUSE: L.diffuse = {p[0], p[1], p[2], p[3]}; break;
    case GL_SPECULAR: L.specular = {p[0], p[1], p[2], p[3]}; break;
    case GL_POSITION: {
      // GL 2.1 2.14.1: the position is transformed by the modelview when glLight is called.
      const Vec4<T> obj{T(p[0]), T(p[1]), T(p[2]), T(p[3])};
      L.position_eye = cast4<double>(transform_point(eye_from_object, obj));
      break;
    }
    case GL_SPOT_DIRECTION: {
      // ... and the spot direction by the upper 3x3 of the modelview (Mesa: TRANSFORM_DIRECTION).
      const Vec3<T> obj{T(p[0]), T(p[1]), T(p[2])};
      L.spot_direction_eye = cast3<double>(transform_direction(eye_from_object, obj));
      L.spot_direction_object = cast3<double>(obj);
      break;
    }
    case GL_SPOT_EXPONENT:
      // NaN passes this test in Mesa (both comparisons are false); so it does here.
      if (p[0] < 0.0f || p[0] > kMaxSpotExponent) return GLError::InvalidValue;
      L.spot_exponent = p[0];
      break;
    case GL_SPOT_CUTOFF:
      if ((p[0] < 0.0f || p[0] > 90.0f) && p[0] != 180.0f) return GLError::InvalidValue;
      L.spot_cutoff = p[0];
      break;
    case GL_CONSTANT_ATTENUATION:
    case GL_LINEAR_ATTENUATION:
    case GL_QUADRATIC_ATTENUATION:
      if (p[0] < 0.0f) return GLError::InvalidValue;
      (pname == GL_CONSTANT_ATTENUATION ? L.constant_attenuation
       : pname == GL_LINEAR_ATTENUATION ? L.linear_attenuation
                                        : L.quadratic_attenuation) = p[0];
      break;
  }
  return GLError::NoError;
}

template <class T>
GLError light_iv(LightingState& s, uint32_t light, uint32_t pname, std::span<const int32_t> p,
                 const Mat4<T>& eye_from_object) {
  float f[4] = {0, 0, 0, 0};
  const int n = light_param_count(pname);
  if (static_cast<int>(p.size()) < n) return GLError::InvalidValue;
  if (pname == GL_AMBIENT || pname == GL_DIFFUSE || pname == GL_SPECULAR) {
    int_colors<T>(p, f);
  } else {
    for (int k = 0; k < n; ++k) f[k] = static_cast<float>(p[k]);
  }
  return light_fv<T>(s, light, pname, std::span<const float>(f, 4), eye_from_object);
}

GLError light_model_fv(LightingState& s, uint32_t pname, std::span<const float> p) {
  const int n = light_model_param_count(pname);
  if (n == 0) return GLError::InvalidEnum;
  if (static_cast<int>(p.size()) < n) return GLError::InvalidValue;
  switch (pname) {
    case GL_LIGHT_MODEL_AMBIENT: s.model.ambient = {p[0], p[1], p[2], p[3]}; break;
    case GL_LIGHT_MODEL_LOCAL_VIEWER: s.model.local_viewer = p[0] != 0.0f; break;
    case GL_LIGHT_MODEL_TWO_SIDE: s.model.two_side = p[0] != 0.0f; break;
    case GL_LIGHT_MODEL_COLOR_CONTROL:
      // The value is compared as a float with the enum converted to float (Mesa light.c).
      if (p[0] == static_cast<float>(GL_SINGLE_COLOR)) {
        s.model.separate_specular = false;
      } else if (p[0] == static_cast<float>(GL_SEPARATE_SPECULAR_COLOR)) {
        s.model.separate_specular = true;
      } else {
        return GLError::InvalidEnum;
      }
      break;
  }
  return GLError::NoError;
}

template <class T>
GLError light_model_iv(LightingState& s, uint32_t pname, std::span<const int32_t> p) {
  float f[4] = {0, 0, 0, 0};
  const int n = light_model_param_count(pname);
  if (static_cast<int>(p.size()) < n) return GLError::InvalidValue;
  if (pname == GL_LIGHT_MODEL_AMBIENT) {
    int_colors<T>(p, f);
  } else if (n == 1) {
    f[0] = static_cast<float>(p[0]);
  }
  return light_model_fv(s, pname, std::span<const float>(f, 4));
}

MaterialMask color_material_mask(uint32_t face, uint32_t mode, GLError* error) {
  *error = GLError::NoError;
  MaterialMask both = 0;
  auto prop = [](MaterialProperty p) {
    return static_cast<MaterialMask>(material_bit(p, kFront) | material_bit(p, kBack));
  };
  switch (mode) {
    case GL_EMISSION: both = prop(MaterialProperty::Emission); break;
    case GL_AMBIENT: both = prop(MaterialProperty::Ambient); break;
    case GL_DIFFUSE: both = prop(MaterialProperty::Diffuse); break;
    case GL_SPECULAR: both = prop(MaterialProperty::Specular); break;
    case GL_AMBIENT_AND_DIFFUSE:
      both = prop(MaterialProperty::Ambient) | prop(MaterialProperty::Diffuse);
      break;
    default: *error = GLError::InvalidEnum; return 0;
  }
  switch (face) {
    case GL_FRONT: return both & kFrontMaterialBits;
    case GL_BACK: return both & kBackMaterialBits;
    case GL_FRONT_AND_BACK: return both;
    default: *error = GLError::InvalidEnum; return 0;
  }
}

GLError material_fv(const LightingState& s, uint32_t face, uint32_t pname,
                    std::span<const float> p, MaterialUpdate* out) {
  MaterialMask faces;
  // Mesa checks the face before the pname.
  switch (face) {
    case GL_FRONT: faces = kFrontMaterialBits; break;
    case GL_BACK: faces = kBackMaterialBits; break;
    case GL_FRONT_AND_BACK: faces = kFrontMaterialBits | kBackMaterialBits; break;
    default: return GLError::InvalidEnum;
  }
  auto both = [](MaterialProperty a) {
    return static_cast<MaterialMask>(material_bit(a, kFront) | material_bit(a, kBack));
  };
  MaterialMask props;
  switch (pname) {
    case GL_EMISSION: props = both(MaterialProperty::Emission); break;
    case GL_AMBIENT: props = both(MaterialProperty::Ambient); break;
    case GL_DIFFUSE: props = both(MaterialProperty::Diffuse); break;
    case GL_SPECULAR: props = both(MaterialProperty::Specular); break;
    case GL_AMBIENT_AND_DIFFUSE:
      props = both(MaterialProperty::Ambient) | both(MaterialProperty::Diffuse);
      break;
    case GL_SHININESS: props = both(MaterialProperty::Shininess); break;
    case GL_COLOR_INDEXES: props = both(MaterialProperty::ColorIndexes); break;
    default: return GLError::InvalidEnum;
  }
  const int n = material_param_count(pname);
  if (static_cast<int>(p.size()) < n) return GLError::InvalidValue;
  if (pname == GL_SHININESS && (p[0] < 0.0f || p[0] > kMaxShininess)) return GLError::InvalidValue;
  MaterialMask mask = static_cast<MaterialMask>(faces & props);
  if (s.color_material.enabled) mask = static_cast<MaterialMask>(mask & ~s.color_material.tracked);
  out->mask = mask;
  out->value = {p[0], n > 1 ? p[1] : 0.0f, n > 2 ? p[2] : 0.0f, n > 3 ? p[3] : 0.0f};
  return GLError::NoError;
}

template <class T>
GLError material_iv(const LightingState& s, uint32_t face, uint32_t pname,
                    std::span<const int32_t> p, MaterialUpdate* out) {
  float f[4] = {0, 0, 0, 0};
  const int n = material_param_count(pname);
  if (static_cast<int>(p.size()) < n) return GLError::InvalidValue;
  if (n == 4) {
    int_colors<T>(p, f);
  } else {
    for (int k = 0; k < n; ++k) f[k] = static_cast<float>(p[k]);
  }
  return material_fv(s, face, pname, std::span<const float>(f, 4), out);
}

void apply_material(MaterialPair& m, const MaterialUpdate& u) {
  for (int face = 0; face < 2; ++face) {
    Material& mat = m[face];
    if (u.mask & material_bit(MaterialProperty::Ambient, face)) mat.ambient = u.value;
    if (u.mask & material_bit(MaterialProperty::Diffuse, face)) mat.diffuse = u.value;
    if (u.mask & material_bit(MaterialProperty::Specular, face)) mat.specular = u.value;
    if (u.mask & material_bit(MaterialProperty::Emission, face)) mat.emission = u.value;
    if (u.mask & material_bit(MaterialProperty::Shininess, face)) mat.shininess = u.value.x;
    if (u.mask & material_bit(MaterialProperty::ColorIndexes, face))
      mat.color_indexes = u.value.xyz();
  }
}

void track_color(MaterialPair& m, const ColorMaterial& cm, const Vec4f& color) {
  if (!cm.enabled) return;
  apply_material(m, MaterialUpdate{cm.tracked, color});
}

GLError color_material(LightingState& s, uint32_t face, uint32_t mode, const Vec4f& current_color) {
  GLError err;
  const MaterialMask mask = color_material_mask(face, mode, &err);
  if (err != GLError::NoError) return err;
  // Naming the face and mode already set changes nothing, as enabling an enabled
  // GL_COLOR_MATERIAL does (set_capability): a glMaterial of a tracked property made meanwhile
  // keeps its value. Mesa's light.c _mesa_ColorMaterial returns early too, before tracking.
  if (s.color_material.face == face && s.color_material.mode == mode) return GLError::NoError;
  s.color_material.face = face;
  s.color_material.mode = mode;
  s.color_material.tracked = mask;
  track_color(s.material, s.color_material, current_color);
  return GLError::NoError;
}

bool set_capability(LightingState& s, uint32_t cap, bool enabled, const Vec4f& current_color) {
  if (const int i = light_index(cap); i >= 0) {
    s.lights[i].enabled = enabled;
    return true;
  }
  switch (cap) {
    case GL_LIGHTING: s.lighting_enabled = enabled; return true;
    case GL_NORMALIZE: s.normalize = enabled; return true;
    case GL_RESCALE_NORMAL: s.rescale_normal = enabled; return true;
    case GL_COLOR_MATERIAL: {
      // Enabling colour material copies the current colour at once (GL 2.1 2.14.3). Enabling it
      // again changes nothing (an enabled capability stays as it is): a glMaterial of a tracked
      // property made meanwhile keeps its value, and Mesa's enable.c returns early too.
      const bool was = s.color_material.enabled;
      s.color_material.enabled = enabled;
      if (enabled && !was) track_color(s.material, s.color_material, current_color);
      return true;
    }
    default: return false;
  }
}

bool is_capability_enabled(const LightingState& s, uint32_t cap, bool* known) {
  *known = true;
  if (const int i = light_index(cap); i >= 0) return s.lights[i].enabled;
  switch (cap) {
    case GL_LIGHTING: return s.lighting_enabled;
    case GL_NORMALIZE: return s.normalize;
    case GL_RESCALE_NORMAL: return s.rescale_normal;
    case GL_COLOR_MATERIAL: return s.color_material.enabled;
    default: *known = false; return false;
  }
}

GLError get_light_fv(const LightingState& s, uint32_t light, uint32_t pname, std::span<float, 4> out) {
  const int i = light_index(light);
  if (i < 0) return GLError::InvalidEnum;
  const Light& L = s.lights[i];
  auto put4 = [&](const Vec4f& v) { out[0] = v.x; out[1] = v.y; out[2] = v.z; out[3] = v.w; };
  switch (pname) {
    case GL_AMBIENT: put4(L.ambient); break;
    case GL_DIFFUSE: put4(L.diffuse); break;
    case GL_SPECULAR: put4(L.specular); break;
    case GL_POSITION: put4(cast4<float>(L.position_eye)); break;
    case GL_SPOT_DIRECTION:
      out[0] = float(L.spot_direction_eye.x);
      out[1] = float(L.spot_direction_eye.y);
      out[2] = float(L.spot_direction_eye.z);
      break;
    case GL_SPOT_EXPONENT: out[0] = L.spot_exponent; break;
    case GL_SPOT_CUTOFF: out[0] = L.spot_cutoff; break;
    case GL_CONSTANT_ATTENUATION: out[0] = L.constant_attenuation; break;
    case GL_LINEAR_ATTENUATION: out[0] = L.linear_attenuation; break;
    case GL_QUADRATIC_ATTENUATION: out[0] = L.quadratic_attenuation; break;
    default: return GLError::InvalidEnum;
  }
  return GLError::NoError;
}

GLError get_material_fv(const LightingState& s, uint32_t face, uint32_t pname,
                        std::span<float, 4> out) {
  int f;
  if (face == GL_FRONT) f = kFront;
  else if (face == GL_BACK) f = kBack;
  else return GLError::InvalidEnum;  // GL_FRONT_AND_BACK is not a query face
  const Material& m = s.material[f];
  auto put4 = [&](const Vec4f& v) { out[0] = v.x; out[1] = v.y; out[2] = v.z; out[3] = v.w; };
  switch (pname) {
    case GL_AMBIENT: put4(m.ambient); break;
    case GL_DIFFUSE: put4(m.diffuse); break;
    case GL_SPECULAR: put4(m.specular); break;
    case GL_EMISSION: put4(m.emission); break;
    case GL_SHININESS: out[0] = m.shininess; break;
    case GL_COLOR_INDEXES:
      out[0] = m.color_indexes.x;
      out[1] = m.color_indexes.y;
      out[2] = m.color_indexes.z;
      break;
    default: return GLError::InvalidEnum;
  }
  return GLError::NoError;
}

GLError get_light_model_fv(const LightingState& s, uint32_t pname, std::span<float, 4> out) {
  switch (pname) {
    case GL_LIGHT_MODEL_AMBIENT:
      out[0] = s.model.ambient.x; out[1] = s.model.ambient.y;
      out[2] = s.model.ambient.z; out[3] = s.model.ambient.w;
      break;
    case GL_LIGHT_MODEL_LOCAL_VIEWER: out[0] = s.model.local_viewer ? 1.0f : 0.0f; break;
    case GL_LIGHT_MODEL_TWO_SIDE: out[0] = s.model.two_side ? 1.0f : 0.0f; break;
    case GL_LIGHT_MODEL_COLOR_CONTROL:
      out[0] = static_cast<float>(s.model.separate_specular ? GL_SEPARATE_SPECULAR_COLOR
                                                            : GL_SINGLE_COLOR);
      break;
    default: return GLError::InvalidEnum;
  }
  return GLError::NoError;
}

template GLError light_fv<float>(LightingState&, uint32_t, uint32_t, std::span<const float>, const Mat4<float>&);
template GLError light_fv<double>(LightingState&, uint32_t, uint32_t, std::span<const float>, const Mat4<double>&);
template GLError light_iv<float>(LightingState&, uint32_t, uint32_t, std::span<const int32_t>, const Mat4<float>&);
template GLError light_iv<double>(LightingState&, uint32_t, uint32_t, std::span<const int32_t>, const Mat4<double>&);
template GLError light_model_iv<float>(LightingState&, uint32_t, std::span<const int32_t>);
template GLError light_model_iv<double>(LightingState&, uint32_t, std::span<const int32_t>);
template GLError material_iv<float>(const LightingState&, uint32_t, uint32_t, std::span<const int32_t>, MaterialUpdate*);
template GLError material_iv<double>(const LightingState&, uint32_t, uint32_t, std::span<const int32_t>, MaterialUpdate*);

}  // namespace fl::lighting
