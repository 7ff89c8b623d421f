// A reference child that crashes, hangs or writes garbage is reported with the scene and what
// happened (the signal, the time limit); the parent carries on. The "reference" here is a small
// script put in place through FIXEDLIGHT_REFERENCE, the override the runner honours.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fixedlight/conformance/compare.h"
#include "fixedlight/conformance/reference.h"
#include "fixedlight/conformance/runner.h"

namespace fc = fl::conformance;
namespace fs = std::filesystem;

namespace {

// Writes an executable shell script and points FIXEDLIGHT_REFERENCE at it for the scope.
class FakeReference {
 public:
  explicit FakeReference(const std::string& body) {
    path_ = fs::temp_directory_path() / ("fl-fake-reference-" + std::to_string(getpid()) + ".sh");
    std::ofstream(path_) << "#!/bin/sh\n" << body << "\n";
    chmod(path_.c_str(), 0755);
    if (const char* old = std::getenv("FIXEDLIGHT_REFERENCE")) old_ = old;
    setenv("FIXEDLIGHT_REFERENCE", path_.c_str(), 1);
  }
  ~FakeReference() {
    if (old_.empty()) unsetenv("FIXEDLIGHT_REFERENCE");
    else setenv("FIXEDLIGHT_REFERENCE", old_.c_str(), 1);
    fs::remove(path_);
  }

 private:
  fs::path path_;
  std::string old_;
};

const fs::path kScene = fs::path(FL_CORPUS_DIR) / "lecture_light.scn";

}  // namespace

TEST_CASE("a reference killed by a signal is reported as crashed, with the signal", "[conformance][fault]") {
  FakeReference crash("kill -SEGV $$");
  const fc::ReferenceRun run = fc::run_reference(kScene, {});
  CHECK(run.status == fc::ReferenceRun::Status::Crashed);
  CHECK_THAT(run.message, Catch::Contains("signal 11") && Catch::Contains("Segmentation fault"));

  // Through the comparison: the scene is named, the verdict is an error, the reason has the signal.
  fc::CompareOptions options;
  const fc::SceneComparison c = fc::compare_scene(kScene, options);
  CHECK(c.scene_name == "lecture_light.scn");
  CHECK(c.verdict == fc::Verdict::Error);
  CHECK_THAT(c.reason, Catch::Contains("signal 11"));
}

TEST_CASE("a reference that aborts is reported with SIGABRT", "[conformance][fault]") {
  FakeReference abort_ref("kill -ABRT $$");
  const fc::ReferenceRun run = fc::run_reference(kScene, {});
  CHECK(run.status == fc::ReferenceRun::Status::Crashed);
  CHECK_THAT(run.message, Catch::Contains("signal 6"));
}

TEST_CASE("a reference that hangs is killed at the time limit and reported as timed out", "[conformance][fault]") {
  FakeReference hang("exec sleep 60");
  fc::ReferenceOptions o;
  o.time_limit_seconds = 1.0;
  const auto start = std::chrono::steady_clock::now();
  const fc::ReferenceRun run = fc::run_reference(kScene, o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(run.status == fc::ReferenceRun::Status::TimedOut);
  CHECK_THAT(run.message, Catch::Contains("did not finish within"));
  CHECK(seconds < 10.0);  // killed, not waited for
}

TEST_CASE("a reference that writes garbage or nothing is a failed run, not a crash of the parent", "[conformance][fault]") {
  {
    FakeReference garbage("echo this is not a reference result");
    const fc::ReferenceRun run = fc::run_reference(kScene, {});
    CHECK(run.status == fc::ReferenceRun::Status::Failed);
    CHECK_THAT(run.message, Catch::Contains("reading the reference result"));
  }
  {
    FakeReference silent("exit 3");
    const fc::ReferenceRun run = fc::run_reference(kScene, {});
    CHECK(run.status == fc::ReferenceRun::Status::Failed);
    CHECK_THAT(run.message, Catch::Contains("exit code 3"));
  }
  {
    FakeReference missing("exec /nonexistent/fl-reference 2>/dev/null");
    const fc::ReferenceRun run = fc::run_reference(kScene, {});
    CHECK(run.status != fc::ReferenceRun::Status::Ok);
  }
}

TEST_CASE("the runner carries on past a crashing reference and reports every scene", "[conformance][fault]") {
  FakeReference crash("kill -SEGV $$");
  fc::RunnerOptions o;
  o.drivers = {fc::Driver::Llvmpipe, fc::Driver::Softpipe};
  o.time_limit_seconds = 5.0;
  const fs::path other = fs::path(FL_CORPUS_DIR) / "lecture_material.scn";
  const fc::RunSummary s = fc::run_scenes({kScene, other}, o);
  REQUIRE(s.results.size() == 4);
  for (const auto& c : s.results) {
    CHECK(c.verdict == fc::Verdict::Error);
    CHECK_THAT(c.reason, Catch::Contains("crashed"));
  }
  CHECK_FALSE(s.ok());
}
