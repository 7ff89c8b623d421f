// Per-term attribution, without OSMesa: the "reference" is the engine making a known mistake
// (a peer deviation), so the right explanation is known, and the attribution must name it.
#include <catch2/catch.hpp>

#include "fixedlight/conformance/attribution.h"
#include "fixedlight/conformance/engine_backend.h"
#include "fixedlight/scenes/parser.h"

namespace fc = fl::conformance;
namespace fli = fl::lighting;
using fl::Arithmetic;

namespace {

std::vector<fc::Attribution> attribute_against(const fl::scenes::Scene& scene, uint32_t deviation) {
  fc::EngineOptions plain;
  plain.rasterize = false;
  fc::EngineOptions wrong = plain;
  wrong.deviations = deviation;
  const auto ours = fc::run_engine<Arithmetic::Float>(scene, plain);
  const auto theirs = fc::run_engine<Arithmetic::Float>(scene, wrong);
  fc::EngineOptions spec = plain;
  spec.keep_draws = spec.keep_lighting_inputs = true;
  const auto truth = fc::run_engine<Arithmetic::Spec>(scene, spec);
  const fc::VertexDiff diff = fc::diff_vertices(Arithmetic::Float, fc::Driver::Softpipe, ours.feedback, theirs.feedback);
  REQUIRE(!diff.worst_colors.empty());
  return fc::attribute_worst_vertices(diff, truth.draws);
}

}  // namespace

TEST_CASE("attribution names the term or factor a known mistake changed", "[conformance][attribution]") {
  const auto scene = fl::scenes::load_scene(std::string(FL_TEST_SCENES_DIR) + "/attribution_spot.scn");

  SECTION("the spot factor ignored for a directional light: the whole light, as if the factor were 1") {
    for (const fc::Attribution& a : attribute_against(scene, fli::kDevDirectionalSpotIgnored)) {
      INFO(a.explanation << " / " << a.note);
      REQUIRE(a.attributed);
      CHECK(a.terms.light[0].spot_factor == Approx(0.5625).epsilon(1e-4));
      REQUIRE(!a.candidates.empty());
      CHECK(a.candidates.front().term == "light 0 as a whole (the spot factor)");
      CHECK_THAT(a.explanation, Catch::Contains("as if the spot factor were 1 instead of 0.5625"));
    }
  }
  SECTION("the ambient term escaping the spot factor: the light's ambient term, scaled by 1/0.5625") {
    for (const fc::Attribution& a : attribute_against(scene, fli::kDevSpotSkipsAmbient)) {
      INFO(a.explanation << " / " << a.note);
      REQUIRE(a.attributed);
      CHECK(a.candidates.front().term == "light 0 ambient");
      CHECK(1.0 + a.candidates.front().scale == Approx(1.0 / 0.5625).epsilon(1e-4));
    }
  }
  SECTION("a table for the specular power: the specular factor") {
    for (const fc::Attribution& a : attribute_against(scene, fli::kDevSpecularPowTable)) {
      INFO(a.explanation << " / " << a.note);
      REQUIRE(a.attributed);
      CHECK(a.candidates.front().term == "light 0 specular");
      CHECK_THAT(a.explanation, Catch::Contains("as if the specular factor (n.h)^shininess were"));
      CHECK(a.candidates.front().residual <= 0.05 * a.pair.color_error * 2);
    }
  }
  SECTION("every attribution's terms sum to the engine's colour") {
    for (const fc::Attribution& a : attribute_against(scene, fli::kDevSpecularPowTable)) {
      const fli::VertexTerms& t = a.terms;
      fl::Vec3d sum = t.emission + t.scene_ambient;
      for (int i = 0; i < t.lights; ++i) sum = sum + t.light[i].ambient + t.light[i].diffuse + t.light[i].specular;
      for (int c = 0; c < 3; ++c) CHECK(sum[c] == Approx(a.pair.engine.color[c]).margin(1e-5));
    }
  }
}
