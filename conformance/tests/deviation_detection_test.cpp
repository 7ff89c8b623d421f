// Proof that the corpus catches every mistake of shared/notes/peer-deviations.md: the engine makes
// each one on purpose (lighting/deviation.h) and the corpus, compared with OSMesa llvmpipe, must
// fail somewhere. The reference runs once per scene and serves the baseline and all twelve runs.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "fixedlight/conformance/compare.h"
#include "fixedlight/conformance/runner.h"
#include "fixedlight/lighting/deviation.h"
#include "fixedlight/scenes/parser.h"

namespace fc = fl::conformance;
namespace fli = fl::lighting;

namespace {

struct SceneOutcome {
  std::string scene;
  fc::Verdict baseline = fc::Verdict::Error;
  std::string baseline_reason;
  std::map<uint32_t, fc::SceneComparison> with;  // by deviation bit (verdict and reason kept)
};

SceneOutcome run_one(fc::PreparedInputs& inputs, const std::filesystem::path& source) {
  SceneOutcome o;
  o.scene = source.filename().string();
  const std::filesystem::path file = inputs.scene_for(source);  // a program or trace becomes a scene
  const fl::scenes::Scene scene = fl::scenes::load_scene(file);
  fc::ReferenceOptions ro;
  ro.driver = fc::Driver::Llvmpipe;  // pixels are compared against llvmpipe, so it sees the most
  const fc::ReferenceRun ref = fc::run_reference(file, ro);
  fc::CompareOptions co;
  co.driver = ro.driver;
  if (file != source) co.source = source;
  const fc::SceneComparison base = fc::compare_with_reference(file, scene, ref, co);
  o.baseline = base.verdict;
  o.baseline_reason = base.reason;
  // With a deviation on, the difference is the engine's own mistake: no reference defect's
  // variation is tried on it (a catch is a failing comparison).
  co.recognise_defects = false;
  for (const fli::PeerDeviationInfo& d : fli::peer_deviations()) {
    co.deviations = d.bit;
    fc::SceneComparison c = fc::compare_with_reference(file, scene, ref, co);
    c.engine_images.clear();
    c.reference_images.clear();
    o.with.emplace(d.bit, std::move(c));
  }
  return o;
}

}  // namespace

TEST_CASE("every peer deviation is off by default", "[conformance][deviations]") {
  CHECK(fc::CompareOptions{}.deviations == 0);
  CHECK(fli::BatchTraits{}.deviations == 0);
  REQUIRE(fli::peer_deviations().size() == 12);
  int row = 1;
  for (const fli::PeerDeviationInfo& d : fli::peer_deviations()) {
    CHECK(d.row == row++);
    CHECK(fli::peer_deviation_from_name(d.name) == d.bit);
    CHECK(fli::peer_deviation_name(d.bit) == d.name);
  }
}

TEST_CASE("the corpus catches every peer deviation", "[conformance][deviations]") {
  const auto files = fc::collect_scenes({FL_CORPUS_DIR});
  REQUIRE(files.size() >= 40);
  fc::PreparedInputs inputs;
  std::vector<SceneOutcome> outcomes(files.size());
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::string failure;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < files.size();) {
      try {
        outcomes[i] = run_one(inputs, files[i]);
      } catch (const std::exception& e) {
        std::lock_guard lock(failure_mutex);
        failure = files[i].string() + ": " + e.what();
      }
    }
  };
  const unsigned threads = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  REQUIRE(failure.empty());

  // Without a deviation every scene passes or shows its listed defect: a deviation's failures
  // are then its own.
  for (const SceneOutcome& o : outcomes) {
    INFO(o.scene << ": " << o.baseline_reason);
    CHECK((o.baseline == fc::Verdict::Pass || o.baseline == fc::Verdict::KnownDefect));
  }

  std::string table = fmt::format("Peer-deviation detection over {} corpus scenes (llvmpipe):\n", files.size());
  table += fmt::format("{:>3}  {:<30} {:>6}  {}\n", "row", "deviation", "caught", "scenes that catch it");
  std::string details = "\nEvery catching scene, and why it fails:\n";
  for (const fli::PeerDeviationInfo& d : fli::peer_deviations()) {
    std::vector<const fc::SceneComparison*> caught;
    for (const SceneOutcome& o : outcomes) {
      const fc::SceneComparison& c = o.with.at(d.bit);
      if (c.verdict == fc::Verdict::Fail || c.verdict == fc::Verdict::Error) caught.push_back(&c);
    }
    std::string names;
    for (std::size_t k = 0; k < caught.size() && k < 3; ++k) names += (k ? ", " : "") + caught[k]->scene_name;
    if (caught.size() > 3) names += fmt::format(", and {} more", caught.size() - 3);
    table += fmt::format("{:>3}  {:<30} {:>6}  {}\n", d.row, d.name, caught.size(), caught.empty() ? "NOT CAUGHT" : names);
    details += fmt::format("{} {} ({}):\n", d.row, d.name, d.summary);
    for (const fc::SceneComparison* c : caught) details += fmt::format("  {}: {}\n", c->scene_name, c->reason);
    INFO("deviation " << d.row << " " << d.name << " (" << d.summary << ")");
    CHECK(!caught.empty());
  }
  std::cout << table << std::flush;
  std::ofstream("deviation-detection.txt") << table << details;  // in the test's working folder
}
