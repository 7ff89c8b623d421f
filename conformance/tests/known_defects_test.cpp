// Known reference defects recognised by their behaviour: a scene, program or trace whose name is
// not in conformance/known_defects.json still names the defect it meets, and only when the
// defect's variation explains the whole difference.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include "fixedlight/conformance/compare.h"
#include "fixedlight/conformance/known_defects.h"
#include "fixedlight/lighting/deviation.h"
#include "fixedlight/lighting/spec_conditions.h"
#include "fixedlight/scenes/parser.h"

namespace fc = fl::conformance;
namespace fs = std::filesystem;

namespace {

fs::path unlisted_copy(const fs::path& scene, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fixedlight-known-defects-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path copy = dir / name;
  fs::copy_file(scene, copy, fs::copy_options::overwrite_existing);
  return copy;
}

fc::Driver driver_from(const std::string& name) {
  return name == "softpipe" ? fc::Driver::Softpipe : fc::Driver::Llvmpipe;
}

// A corpus scene compared without the term attribution (which these tests do not read).
fc::SceneComparison compare_corpus(const std::string& name, fc::Driver driver) {
  fc::CompareOptions o;
  o.driver = driver;
  o.attribute = false;
  return fc::compare_scene(fs::path(FL_CORPUS_DIR) / name, o);
}

}  // namespace

TEST_CASE("a known defect is recognised in a scene whose name is not in the registry", "[conformance][defects]") {
  // Every defect that has a variation, through the first corpus scene that shows it, renamed so
  // that the registry's scene list cannot match it.
  std::size_t recognised = 0;
  for (const fc::KnownDefect& d : fc::known_defects()) {
    if (d.variations.empty() || d.scenes.empty()) continue;
    const fs::path listed = fs::path(FL_CORPUS_DIR) / d.scenes.front();
    if (listed.extension() != ".scn") continue;  // programs and traces are the program tests' business
    const std::string driver = d.variations.begin()->first;
    INFO(d.id << " through " << listed.filename().string() << " on " << driver);
    fc::CompareOptions o;
    o.driver = driver_from(driver);
    o.attribute = false;
    const fc::SceneComparison by_list = fc::compare_scene(listed, o);
    REQUIRE(by_list.verdict == fc::Verdict::KnownDefect);
    REQUIRE(by_list.defect == &d);
    CHECK_FALSE(by_list.defect_by_behaviour);

    const fs::path copy = unlisted_copy(listed, "unlisted_" + std::to_string(recognised) + ".scn");
    REQUIRE(fc::known_defect_for(copy.filename().string(), driver) == nullptr);
    const fc::SceneComparison by_behaviour = fc::compare_scene(copy, o);
    INFO(by_behaviour.reason);
    CHECK(by_behaviour.verdict == fc::Verdict::KnownDefect);
    CHECK(by_behaviour.defect == &d);
    CHECK(by_behaviour.defect_by_behaviour);
    CHECK_THAT(by_behaviour.reason, Catch::StartsWith(d.id + ": "));
    CHECK_THAT(by_behaviour.reason, Catch::Contains("recognised by its behaviour"));
    ++recognised;
  }
  CHECK(recognised >= 8);
}

TEST_CASE("a difference no defect's variation explains stays a failure", "[conformance][defects]") {
  // The engine made to skip the spot factor on the ambient term (a peer's mistake, not Mesa's):
  // a real difference that no registered variation removes.
  fc::CompareOptions o;
  o.driver = fc::Driver::Softpipe;
  o.attribute = false;
  o.deviations = fl::lighting::kDevSpotSkipsAmbient;
  const fc::SceneComparison c = fc::compare_scene(fs::path(FL_CORPUS_DIR) / "light_spot_ambient.scn", o);
  INFO(c.reason);
  CHECK(c.verdict == fc::Verdict::Fail);
  CHECK(c.defect == nullptr);
  CHECK_FALSE(c.defect_by_behaviour);
}

TEST_CASE("a clean comparison tries no variation and names no defect", "[conformance][defects]") {
  const fc::SceneComparison c = compare_corpus("light_spot_ambient.scn", fc::Driver::Softpipe);
  CHECK(c.verdict == fc::Verdict::Pass);
  CHECK(c.defect == nullptr);
}

TEST_CASE("a known defect without a variation is recognised by its signature in an unlisted scene",
          "[conformance][defects]") {
  // Every defect with a signature (an input beyond float's range: only the spec mode differs),
  // through its corpus scene renamed, on both drivers.
  std::size_t recognised = 0;
  for (const fc::KnownDefect& d : fc::known_defects()) {
    if (!d.signature || d.scenes.empty()) continue;
    const fs::path listed = fs::path(FL_CORPUS_DIR) / d.scenes.front();
    for (const std::string& driver : d.drivers) {
      INFO(d.id << " through " << listed.filename().string() << " on " << driver);
      fc::CompareOptions o;
      o.driver = driver_from(driver);
      o.attribute = false;
      const fs::path copy = unlisted_copy(listed, "unlisted_signature_" + std::to_string(recognised) + ".scn");
      REQUIRE(fc::known_defect_for(copy.filename().string(), driver) == nullptr);
      const fc::SceneComparison c = fc::compare_scene(copy, o);
      INFO(c.reason);
      CHECK(c.verdict == fc::Verdict::KnownDefect);
      CHECK(c.defect == &d);
      CHECK(c.defect_by_signature);
      // The range defects are single precision itself: the float mode matches the reference.
      if (d.signature != fl::lighting::kTwoSidedPerVertexBackMaterial) CHECK(c.float_diff.pass());
      CHECK_THAT(c.reason, Catch::Contains("recognised by its signature"));
      ++recognised;
    }
  }
  // far-positional-light-vanishes, normal-outside-float-range, two-sided-back-material-x-only,
  // two drivers each
  CHECK(recognised >= 6);
}

TEST_CASE("a difference only the spec mode shows credits no variation", "[conformance][defects]") {
  // Tiny normals under GL_NORMALIZE differ only in the spec mode (the float mode matches the
  // reference bit for bit). Every variation would then "match" without explaining anything (the
  // first in the registry used to be named): the defect named is the one whose signature the
  // vertices meet, and no variation is.
  fc::CompareOptions o;
  o.driver = fc::Driver::Softpipe;
  o.attribute = false;
  const fs::path copy = unlisted_copy(fs::path(FL_CORPUS_DIR) / "defect_normal_outside_float_range.scn",
                                      "unlisted_spec_only.scn");
  const fc::SceneComparison c = fc::compare_scene(copy, o);
  INFO(c.reason);
  CHECK(c.float_diff.pass());
  CHECK_FALSE(c.spec_diff.pass());
  REQUIRE(c.defect != nullptr);
  CHECK(c.defect->id == "normal-outside-float-range");
  CHECK(c.defect_by_signature);
  CHECK(c.defect->variations.empty());
  CHECK_THAT(c.reason, !Catch::Contains("with variation"));
}

TEST_CASE("GL-undefined vertex values are left to the float mode, which matches them bit for bit",
          "[conformance][defects]") {
  // A light exactly at a vertex: both references give NaN, the float mode too; the spec mode's
  // documented value is finite and is not compared.
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    const fc::SceneComparison c = compare_corpus("degenerate_light_at_vertex.scn", driver);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::Pass);
    CHECK(c.spec_diff.undefined_by_gl > 0);
    CHECK(c.float_diff.pass());
    CHECK(c.float_diff.stats[fc::kR].max_ulps == 0.0);
    CHECK_THAT(c.reason, Catch::Contains("GL leaves undefined"));
  }
}

TEST_CASE("a scene meeting two known defects names both, when only their variations together explain it",
          "[conformance][defects]") {
  // Written from the README alone: shininess 0 with a spot light (shininess-zero-lit-exponent)
  // and vertices with w != 1 (vertex-w-not-divided) in one scene.
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    const fc::SceneComparison c = compare_corpus("user_extreme_misc.scn", driver);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::KnownDefect);
    REQUIRE(c.defect != nullptr);
    REQUIRE(c.second_defect != nullptr);
    const std::set<std::string> named{c.defect->id, c.second_defect->id};
    CHECK(named == std::set<std::string>{"shininess-zero-lit-exponent", "vertex-w-not-divided"});
    CHECK_THAT(c.reason, Catch::Contains("together matches the reference"));
  }
}

TEST_CASE("two defects that change nothing alone are found together", "[conformance][defects]") {
  // A projective modelview with a positional light: the 4x4 normal matrix alone and the undivided
  // eye vertex alone each leave n.VP on the wrong side of 0, so neither comes closer; only every
  // pair tried finds them.
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    const fc::SceneComparison c = compare_corpus("projective_modelview_positional_light.scn", driver);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::KnownDefect);
    REQUIRE(c.defect != nullptr);
    REQUIRE(c.second_defect != nullptr);
    const std::set<std::string> named{c.defect->id, c.second_defect->id};
    CHECK(named == std::set<std::string>{"normal-matrix-4x4-inverse", "vertex-w-not-divided"});
    CHECK_THAT(c.reason, Catch::Contains("neither alone does"));
  }
}

TEST_CASE("glColorMaterial switching while enabled leaves vbo's copy owed until the draw", "[conformance][defects]") {
  // light.c _mesa_ColorMaterial: FLUSH_VERTICES, then FLUSH_CURRENT and the update; the owed
  // template copy brings the earlier glMaterial back at the draw, also after a redundant glEnable.
  const fc::SceneComparison c = compare_corpus("color_material_switch_pending.scn", fc::Driver::Softpipe);
  INFO(c.reason);
  CHECK(c.verdict == fc::Verdict::KnownDefect);
  REQUIRE(c.defect != nullptr);
  CHECK(c.defect->id == "color-material-enable-keeps-pending-material");
  CHECK(c.second_defect == nullptr);
  // The spec mode follows GL (the ambient tracks the colour): the first two frames' 6 vertices
  // differ; in the third a glColor of a new colour makes Mesa's copy track it again; the fourth's
  // 2 (a state change spends the owed copy before a redundant glEnable) differ too.
  CHECK(c.spec_diff.out_of_tolerance == 8);
}

TEST_CASE("a variation that leaves exactly a signature names both defects", "[conformance][defects]") {
  // Shininess 0 under attenuation (a variation) and the two-sided back material's X-only
  // products (a signature, no variation) on the same vertices.
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    const fc::SceneComparison c = compare_corpus("two_sided_back_material_attenuated.scn", driver);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::KnownDefect);
    REQUIRE(c.defect != nullptr);
    REQUIRE(c.second_defect != nullptr);
    CHECK(c.second_defect->id == "two-sided-back-material-x-only");
    CHECK(c.second_by_signature);
    CHECK(c.defect->variation_for(std::string(fc::driver_name(driver))) != nullptr);
    CHECK_THAT(c.reason, Catch::Contains("recognised by behaviour and signature"));
  }
}

TEST_CASE("random-scene classes: the signature in pixels, pairs in colour sums, structure by llvmpipe's arithmetic",
          "[conformance][defects]") {
  {
    // The X-only back products in the back secondary colour: only llvmpipe's pixels show them.
    const fc::SceneComparison c = compare_corpus("two_sided_back_secondary_pixels.scn", fc::Driver::Llvmpipe);
    INFO(c.reason);
    CHECK(c.float_diff.pass());
    CHECK(c.verdict == fc::Verdict::KnownDefect);
    REQUIRE(c.defect != nullptr);
    CHECK(c.defect->id == "two-sided-back-material-x-only");
    CHECK(c.defect_by_signature);
    CHECK(compare_corpus("two_sided_back_secondary_pixels.scn", fc::Driver::Softpipe).verdict == fc::Verdict::Pass);
  }
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    // Two defects in the secondary colour: feedback matches, the colour sums do not.
    const fc::SceneComparison c = compare_corpus("colour_sum_two_defects.scn", driver);
    INFO(c.reason);
    CHECK(c.float_diff.pass());
    CHECK(c.float_sums.out_of_tolerance > 0);
    CHECK(c.verdict == fc::Verdict::KnownDefect);
    REQUIRE(c.defect != nullptr);
    REQUIRE(c.second_defect != nullptr);
    const std::set<std::string> named{c.defect->id, c.second_defect->id};
    CHECK(named == std::set<std::string>{"shininess-zero-lit-exponent", "color-material-enable-keeps-pending-material"});
  }
  {
    // A variation judged with llvmpipe's program arithmetic where the structure rests on it.
    const fc::SceneComparison c = compare_corpus("cull_teapot_pending_material.scn", fc::Driver::Llvmpipe);
    INFO(c.reason);
    // The streams line up once the slivers culled on one side only are left unpaired.
    CHECK(c.float_diff.structure_ok);
    CHECK(std::any_of(c.float_diff.outside.begin(), c.float_diff.outside.end(),
                      [](const fc::VertexDiff::Outside& o) { return o.facing_rounding; }));
    CHECK(c.verdict == fc::Verdict::KnownDefect);
    REQUIRE(c.defect != nullptr);
    CHECK(c.defect->id == "color-material-enable-keeps-pending-material");
  }
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    // A clip-made vertex's z: the float mode exact, the spec mode off by the reference's rounding
    // (within kSpecWindowZRounding).
    const fc::SceneComparison c = compare_corpus("clipped_vertex_depth.scn", driver);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::Pass);
    CHECK(c.float_diff.stats[fc::kZ].max_abs == 0.0);
    CHECK(c.spec_diff.stats[fc::kZ].max_abs > fc::kSpecWindowZ.value);
    CHECK(c.spec_diff.z_rounding_by_reference > 0);
    CHECK_THAT(c.reason, Catch::Contains("the reference's float transform and clipping only"));
  }
}

TEST_CASE("three defects on the same vertices are named together, and an amplified pow is llvmpipe's own",
          "[conformance][defects]") {
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    const fc::SceneComparison c = compare_corpus("three_defects_projective_pending.scn", driver);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::KnownDefect);
    REQUIRE(c.defect != nullptr);
    REQUIRE(c.second_defect != nullptr);
    REQUIRE(c.third_defect != nullptr);
    const std::set<std::string> named{c.defect->id, c.second_defect->id, c.third_defect->id};
    CHECK(named == std::set<std::string>{"normal-matrix-4x4-inverse", "vertex-w-not-divided",
                                         "color-material-enable-keeps-pending-material"});
  }
  const fc::SceneComparison c = compare_corpus("amplified_pow_llvmpipe.scn", fc::Driver::Llvmpipe);
  INFO(c.reason);
  CHECK(c.float_diff.out_of_tolerance > 0);
  CHECK(c.colours_from_llvmpipe_program);
  CHECK(c.llvmpipe_diff.pass());
  CHECK(c.verdict == fc::Verdict::Pass);
  // With the spec mode off too, above 1 on both sides: counted apart as saturated.
  const fc::SceneComparison both = compare_corpus("amplified_pow_spec_saturated.scn", fc::Driver::Llvmpipe);
  INFO(both.reason);
  CHECK(both.colours_from_llvmpipe_program);
  CHECK(both.spec_diff.saturated_by_reference > 0);
  CHECK(both.verdict == fc::Verdict::Pass);
  // The same for a colour sum.
  const fc::SceneComparison sum = compare_corpus("amplified_pow_colour_sum.scn", fc::Driver::Llvmpipe);
  INFO(sum.reason);
  CHECK(sum.float_sums.out_of_tolerance > 0);
  CHECK(sum.sums_from_llvmpipe_program);
  CHECK(sum.verdict == fc::Verdict::Pass);
  // A defect of llvmpipe's program is not hidden by its flavour: the spec mode still differs.
  const fc::SceneComparison p = compare_corpus("defect_pow_zero_zero.scn", fc::Driver::Llvmpipe);
  CHECK_FALSE(p.colours_from_llvmpipe_program);
  CHECK(p.verdict == fc::Verdict::KnownDefect);
}

TEST_CASE("spec-mode colours that differ only above 1 are the reference's amplified rounding", "[conformance][defects]") {
  // (n.h)^59.7 with n.h > 1: the exact and the float colours are thousands, apart by 2e-5
  // relative; both clamp to 1, and the float mode matches the reference.
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    const fc::SceneComparison c = compare_corpus("saturated_amplified_specular.scn", driver);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::Pass);
    CHECK(c.float_diff.pass());
    CHECK(c.spec_diff.saturated_by_reference > 0);
    CHECK_THAT(c.reason, Catch::Contains("GL's clamp makes them equal"));
  }
}

TEST_CASE("random seeds 1001-2000: slivers, vbo's split and flushes, a variation with the signature in pixels",
          "[conformance][defects]") {
  const auto named = [](const fc::SceneComparison& c, const std::string& id) {
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::KnownDefect);
    REQUIRE(c.defect != nullptr);
    CHECK(c.defect->id == id);
  };
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    // The teapot's pole: which sliver the reference culls is its rounding; the spec mode keeps
    // others, the float mode the same.
    const fc::SceneComparison poles = compare_corpus("teapot_pole_slivers.scn", driver);
    INFO(poles.reason);
    CHECK(poles.verdict == fc::Verdict::Pass);
    CHECK(poles.float_diff.pass());
    CHECK(poles.spec_diff.facing_by_reference > 0);
    CHECK(poles.spec_diff.out_of_tolerance == 0);
    // A primitive split where its vertex format grows; the material vbo copies at glBegin; a
    // glColorMaterial naming what is set.
    named(compare_corpus("defect_vbo_wrap_splits_primitive.scn", driver), "vbo-wrap-splits-primitive");
    named(compare_corpus("pending_material_begin_reset.scn", driver), "color-material-enable-keeps-pending-material");
    named(compare_corpus("redundant_color_material_pending.scn", driver),
          "color-material-enable-keeps-pending-material");
    named(compare_corpus("amplified_pow_color3_alpha.scn", driver), "color3-keeps-stale-alpha");
  }
  {
    // Another apex sliver kept by the plain float mode; llvmpipe's arithmetic keeps the same.
    const fc::SceneComparison c = compare_corpus("cone_apex_slivers_projective.scn", fc::Driver::Llvmpipe);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::Pass);
    CHECK(c.float_diff.structure_ok);
    CHECK(c.float_diff.out_of_tolerance > 0);
    CHECK(c.structure_from_llvmpipe_program);
  }
  {
    // Colour sums near 1e26: the spec mode's are apart above 1 only, the llvmpipe flavour's exact.
    const fc::SceneComparison c = compare_corpus("amplified_pow_rescale_sums.scn", fc::Driver::Llvmpipe);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::Pass);
    CHECK(c.spec_sums.saturated_by_reference > 0);
    CHECK(c.sums_from_llvmpipe_program);
  }
  {
    // The variation mends the vertices, the signature's pattern is left in the pixels.
    const fc::SceneComparison c = compare_corpus("projective_normals_back_x_only_pixels.scn", fc::Driver::Llvmpipe);
    named(c, "normal-matrix-4x4-inverse");
    REQUIRE(c.second_defect != nullptr);
    CHECK(c.second_defect->id == "two-sided-back-material-x-only");
    CHECK(c.second_by_signature);
  }
}

TEST_CASE("random seeds 2001-3000: slivers in polygon modes, clipped vertices after an empty draw, two variations "
          "leaving the signature",
          "[conformance][defects]") {
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    for (const char* scene : {"teapot_pole_slivers_line_mode.scn", "cone_apex_slivers_point_mode.scn",
                              "cone_apex_slivers_point_mode_two_sided.scn", "teapot_pole_points_shared_corners.scn",
                              "cone_apex_points_neighbour_triangles.scn", "teapot_pole_lines_two_sided_face.scn"}) {
      const fc::SceneComparison c = compare_corpus(scene, driver);
      INFO(scene << ": " << c.reason);
      CHECK(c.verdict == fc::Verdict::Pass);
    }
    {
      // Every compared vertex made by clipping, its draw found by the replay's marker.
      const fc::SceneComparison c = compare_corpus("two_sided_back_diffuse_clipped_after_empty_draw.scn", driver);
      INFO(c.reason);
      if (driver == fc::Driver::Llvmpipe) {
        CHECK(c.verdict == fc::Verdict::KnownDefect);
        REQUIRE(c.defect != nullptr);
        CHECK(c.defect->id == "two-sided-back-material-x-only");
        CHECK(c.defect_by_signature);
      } else {
        CHECK(c.verdict == fc::Verdict::Pass);  // softpipe's back colours here match the equation's
      }
    }
    for (const auto& [scene, first, second] :
         {std::tuple{"two_sided_back_specular_projective.scn", "vertex-w-not-divided", "normal-matrix-4x4-inverse"},
          std::tuple{"two_sided_back_ambient_pending_material.scn", "shininess-zero-lit-exponent",
                     "color-material-enable-keeps-pending-material"}}) {
      const fc::SceneComparison c = compare_corpus(scene, driver);
      INFO(scene << ": " << c.reason);
      CHECK(c.verdict == fc::Verdict::KnownDefect);
      REQUIRE(c.defect != nullptr);
      REQUIRE(c.second_defect != nullptr);
      REQUIRE(c.third_defect != nullptr);
      CHECK(c.third_by_signature);
      CHECK(std::set<std::string>{c.defect->id, c.second_defect->id} == std::set<std::string>{first, second});
      CHECK(c.third_defect->id == "two-sided-back-material-x-only");
    }
  }
}

TEST_CASE("four defects on one scene are named together: the closest triple and one more", "[conformance][defects]") {
  const fc::SceneComparison c = compare_corpus("four_defects_llvmpipe_pow.scn", fc::Driver::Llvmpipe);
  INFO(c.reason);
  CHECK(c.verdict == fc::Verdict::KnownDefect);
  REQUIRE(c.defect != nullptr);
  REQUIRE(c.second_defect != nullptr);
  REQUIRE(c.third_defect != nullptr);
  REQUIRE(c.fourth_defect != nullptr);
  CHECK(std::set<std::string>{c.defect->id, c.second_defect->id, c.third_defect->id, c.fourth_defect->id} ==
        std::set<std::string>{"shininess-zero-lit-exponent", "color-material-enable-keeps-pending-material",
                              "color3-keeps-stale-alpha", "llvmpipe-pow-zero-zero"});
  // The same scene on softpipe needs only the first three.
  const fc::SceneComparison s = compare_corpus("four_defects_llvmpipe_pow.scn", fc::Driver::Softpipe);
  INFO(s.reason);
  CHECK(s.verdict == fc::Verdict::KnownDefect);
  CHECK(s.third_defect != nullptr);
  CHECK(s.fourth_defect == nullptr);
}

TEST_CASE("against llvmpipe a variation's trial judges colour sums by llvmpipe's arithmetic", "[conformance][defects]") {
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe}) {
    const fc::SceneComparison c = compare_corpus("shininess_zero_sums_amplified_pow.scn", driver);
    INFO(c.reason);
    CHECK(c.verdict == fc::Verdict::KnownDefect);
    REQUIRE(c.defect != nullptr);
    CHECK(c.defect->id == "shininess-zero-lit-exponent");
  }
}

namespace {

// shininess-zero-lit-exponent named by its variation, two-sided-back-material-x-only beside it by
// its signature.
void check_shininess_zero_with_back_x_only(const fc::SceneComparison& c) {
  INFO(c.reason);
  CHECK(c.verdict == fc::Verdict::KnownDefect);
  REQUIRE(c.defect != nullptr);
  CHECK(c.defect->id == "shininess-zero-lit-exponent");
  REQUIRE(c.second_defect != nullptr);
  CHECK(c.second_defect->id == "two-sided-back-material-x-only");
  CHECK(c.second_by_signature);
}

}  // namespace

TEST_CASE("a variation that mends only the colour sums, the signature left in the pixels, names both", "[conformance][defects]") {
  const fc::SceneComparison c = compare_corpus("two_sided_back_specular_sums_shininess_zero.scn", fc::Driver::Llvmpipe);
  check_shininess_zero_with_back_x_only(c);
  CHECK(c.third_defect == nullptr);  // no variation that changes nothing is named with them
}

TEST_CASE("a variation that leaves exactly the signature is named with it, though it moves the stale channels further",
          "[conformance][defects]") {
  for (fc::Driver driver : {fc::Driver::Llvmpipe, fc::Driver::Softpipe})
    check_shininess_zero_with_back_x_only(compare_corpus("two_sided_back_specular_attenuated_shininess_zero.scn", driver));
}

TEST_CASE("defect recognition stops at the comparison's time limit and says so", "[conformance][defects]") {
  // An unexplained difference tries every variation, their pairs, a triple and a quadruple: some
  // 190 engine runs. Under a time limit that the base runs fit in but the trials do not, it stops
  // there, and the failure says why instead of running on.
  const fs::path scene_file = fs::path(FL_CORPUS_DIR) / "light_spot_ambient.scn";
  const fl::scenes::Scene scene = fl::scenes::load_scene(scene_file);
  fc::ReferenceOptions ro;
  ro.driver = fc::Driver::Softpipe;
  const fc::ReferenceRun ref = fc::run_reference(scene_file, ro);
  REQUIRE(ref.status == fc::ReferenceRun::Status::Ok);
  fc::CompareOptions o;
  o.driver = fc::Driver::Softpipe;
  o.attribute = false;
  o.deviations = fl::lighting::kDevSpotSkipsAmbient;
  o.time_limit_seconds = 0.0;  // no limit: every trial
  auto t0 = std::chrono::steady_clock::now();
  const fc::SceneComparison full = fc::compare_with_reference(scene_file, scene, ref, o);
  const double full_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(full.verdict == fc::Verdict::Fail);
  CHECK(full.reason.find("stopped at the time limit") == std::string::npos);
  // The base runs take engine_seconds (the float and spec runs); recognition many times that.
  REQUIRE(full_seconds > 8 * full.engine_seconds);
  o.time_limit_seconds = 3 * full.engine_seconds;
  t0 = std::chrono::steady_clock::now();
  const fc::SceneComparison cut = fc::compare_with_reference(scene_file, scene, ref, o);
  const double cut_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(cut.reason);
  CHECK(cut.verdict == fc::Verdict::Fail);
  CHECK(cut.defect == nullptr);
  CHECK_THAT(cut.reason, Catch::Contains("defect recognition stopped at the time limit"));
  CHECK(cut_seconds < full_seconds / 2);
}
