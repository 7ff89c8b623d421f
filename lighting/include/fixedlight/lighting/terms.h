// The lighting equation of one vertex and one face split into its terms (GL 2.1 section 2.14.1,
// in double precision): emission, the scene ambient, and per light its ambient, diffuse and
// specular terms with the factors that scaled them. The spec mode sums exactly these terms, and
// the conformance report uses them to say which term explains a difference from OSMesa.
#pragma once

#include <array>
#include <string>

#include "fixedlight/lighting/equation.h"

namespace fl::lighting {

struct LightTerms {
  int light = 0;                // GL_LIGHT0 + light
  bool directional = false, spot = false;
  double attenuation = 1.0;     // 1 / (c + l d + q d^2); 1 for a directional light
  double spot_factor = 1.0;     // (max(-VP.s, 0))^exponent inside the cone, 0 outside, 1 without spot
  double n_dot_vp = 0.0;        // max(n . VP, 0)
  // Where the equation's two discontinuities lie: n . VP itself (the specular term exists only
  // above 0) and the spot's c = -VP . s_dli (the vertex is in the cone from cos(cutoff) up).
  double n_dot_vp_signed = 0.0;
  double spot_cos = 1.0;
  // |VP + VP_e| before normalising to h: near 0 (the light opposite the viewer) h is the
  // normalised difference of nearly opposite vectors, and ill-conditioned.
  double half_length = 2.0;
  double n_dot_h = 0.0;         // max(n . h, 0), when n . VP > 0
  double specular_factor = 0.0; // f_i (n . h)^shininess
  double distance = 0.0;        // |VP| before normalising; 0 for a directional light
  // The terms, with attenuation * spot factor applied (rgb):
  Vec3d ambient{}, diffuse{}, specular{};
  // The light's part of the primary colour as the spec mode sums it: (a + d n.VP) * k, and its
  // specular part s * (k f (n.h)^shininess) (primary colour or, separate, secondary colour).
  Vec3d primary_part{}, specular_part{};
};

struct VertexTerms {
  int face = kFront;
  Vec3d emission{};
  Vec3d scene_ambient{};        // a_cs * a_cm
  double alpha = 1.0;           // the diffuse material alpha
  int lights = 0;               // entries of `light` in use
  std::array<LightTerms, kMaxLights> light{};
  bool separate_specular = false;
  Vec4d primary{}, secondary{}; // the unclamped sums, exactly the spec mode's LitColor
  Material material{};          // what the face was lit with (per-vertex and colour-tracked properties in place)
  bool color_tracked[4] = {false, false, false, false};  // emission, ambient, diffuse, specular follow the colour
};

// The spec mode's eye-space geometry of a vertex: what vertex_terms lights with and what
// spec_conditions (spec_conditions.h) inspects, computed in one place.
struct SpecVertexGeometry {
  Vec3d normal{};     // n M^-1 over the upper-left 3x3, rescaled (GL 2.1 2.11.3), not yet normalised
  Vec4d eye{};        // the vertex in eye coordinates, as a homogeneous point
  bool finite = true; // eye.w != 0
  Vec3d point{};      // eye.xyz / eye.w (eye.xyz for a point at infinity)
};
SpecVertexGeometry spec_vertex_geometry(const DerivedLighting<double>& derived, const LightingInput<double>& vertex);
// VP_e: (0, 0, 1) for the infinite viewer, else the unit vector from the vertex to the eye (0 for
// a vertex at infinity).
Vec3d spec_eye_vector(const LightingKey& key, const SpecVertexGeometry& g);

// The terms of one vertex and face, from spec-mode derived state (derive<Arithmetic::Spec>).
VertexTerms vertex_terms(const DerivedLighting<double>& derived, std::span<const MaterialPair> per_vertex_materials,
                         const LightingInput<double>& vertex, int face);

}  // namespace fl::lighting
