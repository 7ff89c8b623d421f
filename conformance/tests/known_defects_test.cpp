// Known reference defects recognised by their behaviour: a scene, program or trace whose name is
// not in conformance/known_defects.json still names the defect it meets, and only when the
// defect's variation explains the whole difference.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "fixedlight/conformance/compare.h"
#include "fixedlight/conformance/known_defects.h"
#include "fixedlight/lighting/deviation.h"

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
  fc::CompareOptions o;
  o.driver = fc::Driver::Softpipe;
  o.attribute = false;
  const fc::SceneComparison c = fc::compare_scene(fs::path(FL_CORPUS_DIR) / "light_spot_ambient.scn", o);
  CHECK(c.verdict == fc::Verdict::Pass);
  CHECK(c.defect == nullptr);
}
