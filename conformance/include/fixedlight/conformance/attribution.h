// Per-term attribution: for the vertices whose colours differ most from OSMesa's, the engine's
// colour split into its terms (lighting::vertex_terms: emission, scene ambient, and per light its
// ambient, diffuse and specular terms with their attenuation and spot factors), and which single
// term or factor, scaled, would turn the engine's colour into the reference's. It says why.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fixedlight/conformance/vertex_diff.h"
#include "fixedlight/lighting/terms.h"
#include "fixedlight/raster/machine.h"

namespace fl::conformance {

// One way to explain a difference: the reference's colour = ours + scale * (this term).
struct TermCandidate {
  std::string term;          // "light 0 diffuse", "light 1 as a whole (attenuation x spot)", ...
  double scale = 0.0;        // least-squares over the usable channels
  double residual = 0.0;     // what remains unexplained (Euclidean, rgb)
  std::string meaning;       // "OSMesa's colour lacks this term", "as if n.VP were 0.31 instead of 0.35"
};

struct Attribution {
  VertexPair pair;           // the vertex as the float-mode vertex diff found it
  bool attributed = false;   // terms were found for it
  std::string note;          // why not, or what limits the attribution (saturated channels...)
  lighting::VertexTerms terms;
  std::string lighting_key;  // the draw's LightingKey::describe()
  std::vector<std::string> state;  // the lighting state of the vertex's draw, one line per item
  Vec4d unclamped{};         // the engine's unclamped colour (spec mode, the chosen face)
  std::vector<TermCandidate> candidates;  // best first, at most three
  std::string explanation;   // one sentence: which term or factor explains the difference
};

// Attributes the float-mode diff's worst vertices, using the spec-mode run's draws with their
// lighting inputs (EngineOptions::keep_draws and keep_lighting_inputs).
std::vector<Attribution> attribute_worst_vertices(const VertexDiff& float_diff,
                                                  const std::vector<raster::ProcessedDraw<Arithmetic::Spec>>& spec_draws);

// The readable lighting state of a draw, one line per item ("light 0: positional at (..) ...").
std::vector<std::string> describe_lighting(const lighting::DerivedLighting<double>& d);

nlohmann::json attribution_json(const Attribution& a);

// A report's JSON as written to a file: indented, ending in a newline, and bytes that are not
// UTF-8 (a file name in another encoding, a string a crafted reference result holds) replaced by
// U+FFFD instead of failing the whole report (nlohmann::json's dump throws on them).
inline std::string json_text(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace fl::conformance
