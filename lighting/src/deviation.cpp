// The table of peer deviations (deviation.h).
#include "fixedlight/lighting/deviation.h"

namespace fl::lighting {
namespace {
constexpr PeerDeviationInfo kDeviations[] = {
    {kDevDirectionalSpotIgnored, 1, "directional-spot-ignored", "spot factor forced to 1 for directional lights"},
    {kDevSpotSkipsAmbient, 2, "spot-skips-ambient", "spot factor applied only when n.VP > 0; ambient escapes it"},
    {kDevAlphaFromColorSum, 3, "alpha-from-color-sum", "alpha from the clamped colour sum, not the diffuse alpha"},
    {kDevSpecularGatedOnNdotH, 4, "specular-gated-on-n-dot-h", "specular gated on n.h > 0 instead of n.VP > 0"},
    {kDevTwoSidedAbsFrontMaterial, 5, "two-sided-abs-front-material", "back faces lit with |n.VP| and the front material"},
    {kDevSpotDirectionNotNormalised, 6, "spot-direction-not-normalised", "spot direction transformed, not normalised"},
    {kDevLocalViewerTypo, 7, "local-viewer-typo", "local-viewer eye vector takes y from x"},
    {kDevDirectionalAsFarPositional, 8, "directional-as-far-positional", "directional light as a far, attenuated point light"},
    {kDevSpecularPowTable, 9, "specular-pow-table", "specular pow from a 256-entry table, index truncated"},
    {kDevSpotDirectionObjectSpace, 10, "spot-direction-object-space", "spot direction kept in object space"},
    {kDevEarlyOutSkips, 11, "early-out-skips", "lights skipped below attenuation 1e-3, specular below 1e-10"},
    {kDevApproximateReciprocals, 12, "approximate-reciprocals", "12-bit reciprocal and reciprocal square root"},
};
}  // namespace

std::span<const PeerDeviationInfo> peer_deviations() { return kDeviations; }

std::string_view peer_deviation_name(uint32_t bit) {
  for (const auto& d : kDeviations)
    if (d.bit == bit) return d.name;
  return "";
}

uint32_t peer_deviation_from_name(std::string_view name) {
  for (const auto& d : kDeviations)
    if (d.name == name) return d.bit;
  return 0;
}

}  // namespace fl::lighting
