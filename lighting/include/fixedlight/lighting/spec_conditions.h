// Where the spec mode's answer for a vertex is not a plain value of GL's equation: GL leaves it
// undefined (a direction of the zero vector is needed), or an input lies outside the range of
// single precision, where any float implementation loses it. The conformance layer uses these to
// name a spec-mode difference instead of failing it; the spec mode's own values there follow the
// documented rules of vecmath.h (normalised) and equation.cpp (attenuation at the light).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "fixedlight/lighting/derive.h"
#include "fixedlight/lighting/equation.h"

namespace fl::lighting {

enum SpecCondition : uint32_t {
  // GL 2.1 2.14.1 needs the unit vector of a zero vector: a light exactly at the vertex (VP), a
  // zero eye-space normal under GL_NORMALIZE (2.11.3), a zero half vector (VP = -VP_e) where the
  // specular term is lit. The spec mode gives the zero vector; references give NaN or anything.
  kUndefinedDirection = 1u << 0,
  // GL_NORMALIZE on a nonzero normal whose squared length lies outside float's normal range
  // (below 2^-126, which flush-to-zero makes 0, or above FLT_MAX): a float implementation's
  // DP3/RSQ loses the normal.
  kNormalOutsideFloatRange = 1u << 1,
  // A positional light whose squared distance from the vertex exceeds FLT_MAX (farther than about
  // 1.8e19): a float implementation's DP3/RSQ makes VP the zero vector.
  kLightDistanceOverflows = 1u << 2,
  // Two-sided lighting with a back material property (ambient, diffuse or specular) that varies
  // per vertex (glColorMaterial on the back face, glMaterial(GL_BACK) inside glBegin/glEnd): the
  // draws where Mesa's X-only back products show (known defect two-sided-back-material-x-only).
  // Unlike the others it marks where the engine's float mode cannot follow the reference.
  kTwoSidedPerVertexBackMaterial = 1u << 3,
};

// The conditions that hold for this vertex (either face), 0 for an ordinary vertex.
uint32_t spec_conditions(const DerivedLighting<double>& d, std::span<const MaterialPair> per_vertex_materials,
                         const LightingInput<double>& v);

// "undefined-direction", "normal-outside-float-range", "light-distance-overflows",
// "two-sided-per-vertex-back-material" (one bit), and
// the readable form of several ("a light at the vertex or a zero normal ...").
std::string spec_condition_name(SpecCondition c);
std::string describe_spec_conditions(uint32_t conditions);
SpecCondition spec_condition_from_name(const std::string& name);  // 0 for an unknown name

}  // namespace fl::lighting
