// Peer deviations: mistakes other fixed-function implementations were found to make (one per row
// of shared/notes/peer-deviations.md). The engine can make each of them on purpose so that a test
// can prove the conformance corpus catches it. They are off by default, only the test suite sets
// them, and no command of the CLI or the conformance runner ever does.
//
// Unlike lighting::Variation (the reference's own quirks, reproduced to explain a difference),
// a deviation is always wrong by the GL spec. They act on the float mode only: the mode whose
// vertices and pixels are compared with the reference.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace fl::lighting {

enum PeerDeviation : uint32_t {
  // 1. The spot factor is forced to 1 for directional lights (ANGLE's GLES1 emulation).
  kDevDirectionalSpotIgnored = 1u << 0,
  // 2. The spot factor is applied only when n.VP > 0, so the ambient term escapes it (TinyGL).
  kDevSpotSkipsAmbient = 1u << 1,
  // 3. Alpha is the clamped sum of the terms' alphas, not the diffuse material alpha (ANGLE).
  kDevAlphaFromColorSum = 1u << 2,
  // 4. The specular term is gated on n.h > 0 instead of n.VP > 0 (ANGLE).
  kDevSpecularGatedOnNdotH = 1u << 3,
  // 5. Two-sided lighting lights back faces with |n.VP|, |n.h| and the front material (TinyGL).
  kDevTwoSidedAbsFrontMaterial = 1u << 4,
  // 6. The spot direction is transformed but never normalised (gl4es).
  kDevSpotDirectionNotNormalised = 1u << 5,
  // 7. The local viewer's eye vector takes its y from x, a typo (TinyGL).
  kDevLocalViewerTypo = 1u << 6,
  // 8. Directional lights are faked as positional lights far away and attenuated (SwiftShader).
  kDevDirectionalAsFarPositional = 1u << 7,
  // 9. The specular power comes from a 256-entry table indexed by truncation (TinyGL, old Mesa).
  kDevSpecularPowTable = 1u << 8,
  // 10. The spot direction is kept in object space, not transformed at glLightfv time (ResidualVM).
  kDevSpotDirectionObjectSpace = 1u << 9,
  // 11. A light is skipped when its attenuation is below 1e-3, a specular term when its
  //     coefficient is below 1e-10 (Mesa's old classic T&L).
  kDevEarlyOutSkips = 1u << 10,
  // 12. Reciprocal and reciprocal square root at partial (12-bit) precision (SwiftShader).
  kDevApproximateReciprocals = 1u << 11,
};

struct PeerDeviationInfo {
  uint32_t bit;
  int row;                     // the row of peer-deviations.md
  std::string_view name;       // "directional-spot-ignored", ...
  std::string_view summary;    // one line
};

// All twelve, in row order.
std::span<const PeerDeviationInfo> peer_deviations();
// The name of one deviation bit and back; "" / 0 if unknown.
std::string_view peer_deviation_name(uint32_t bit);
uint32_t peer_deviation_from_name(std::string_view name);

}  // namespace fl::lighting
