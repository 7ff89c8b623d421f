// A reference child that crashes, hangs or writes garbage is reported with the scene and what
// happened (the signal, the time limit); the parent carries on. The "reference" here is a small
// script put in place through FIXEDLIGHT_REFERENCE, the override the runner honours.
#include <GL/gl.h>
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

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

// kScene through the reference under a time limit of 1 s, and the seconds it took.
std::pair<fc::ReferenceRun, double> run_with_one_second_limit() {
  fc::ReferenceOptions o;
  o.time_limit_seconds = 1.0;
  const auto start = std::chrono::steady_clock::now();
  fc::ReferenceRun run = fc::run_reference(kScene, o);
  return {std::move(run), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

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
  const auto [run, seconds] = run_with_one_second_limit();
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

TEST_CASE("a serving reference child answers many scenes as one-shot children do", "[conformance][fault]") {
  // One process for every scene, and the same results, frames and feedback included.
  fc::ReferenceServer server(fc::Driver::Llvmpipe);
  for (const char* name : {"lecture_light.scn", "prim_triangles.scn", "lecture_light.scn", "error_begin_end.scn"}) {
    const fs::path scene = fs::path(FL_CORPUS_DIR) / name;
    const fc::ReferenceRun served = server.run(scene, {});
    const fc::ReferenceRun alone = fc::run_reference(scene, {});
    INFO(name << ": " << served.message);
    REQUIRE(served.status == fc::ReferenceRun::Status::Ok);
    CHECK(served.renderer == alone.renderer);
    CHECK(served.errors == alone.errors);
    REQUIRE(served.frames.size() == alone.frames.size());
    for (std::size_t k = 0; k < served.frames.size(); ++k) {
      CHECK(served.frames[k].rgba == alone.frames[k].rgba);
      CHECK(served.frames[k].depth == alone.frames[k].depth);
    }
    REQUIRE(served.feedback.size() == alone.feedback.size());
    for (std::size_t k = 0; k < served.feedback.size(); ++k) {
      REQUIRE(served.feedback[k].count == alone.feedback[k].count);
      for (int v = 0; v < served.feedback[k].count; ++v) {
        CHECK(served.feedback[k].v[v].window.x == alone.feedback[k].v[v].window.x);
        CHECK(served.feedback[k].v[v].color.x == alone.feedback[k].v[v].color.x);
      }
    }
  }
  CHECK(server.children_started() == 1);
  CHECK(server.scenes_run() == 4);
  // A scene the child cannot read is that scene's bad input; the child goes on serving.
  const fc::ReferenceRun missing = server.run("/nonexistent/scene.scn", {});
  CHECK(missing.status == fc::ReferenceRun::Status::BadInput);
  CHECK(server.run(kScene, {}).status == fc::ReferenceRun::Status::Ok);
  CHECK(server.children_started() == 1);
  // A child serves kScenesPerChild scenes at most (Mesa's memory per context), then is replaced.
  for (uint64_t k = server.scenes_run(); k < fc::ReferenceServer::kScenesPerChild + 1; ++k) server.run(kScene, {});
  CHECK(server.children_started() == 2);
}

TEST_CASE("a serving reference child that crashes or hangs is replaced for the next scene", "[conformance][fault]") {
  {
    FakeReference crash("kill -SEGV $$");
    fc::ReferenceServer server(fc::Driver::Llvmpipe);
    for (int k = 0; k < 2; ++k) {
      const fc::ReferenceRun run = server.run(kScene, {});
      CHECK(run.status == fc::ReferenceRun::Status::Crashed);
    }
    CHECK(server.children_started() == 2);
  }
  {
    FakeReference hang("exec sleep 60");
    fc::ReferenceServer server(fc::Driver::Llvmpipe);
    fc::ReferenceOptions o;
    o.time_limit_seconds = 0.5;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < 2; ++k) CHECK(server.run(kScene, o).status == fc::ReferenceRun::Status::TimedOut);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(seconds < 10.0);
    CHECK(server.children_started() == 2);
  }
  {
    // Garbage instead of a length and a result: not readable, reported, the child replaced.
    FakeReference garbage("head -c 20 /dev/urandom; exec sleep 60");
    fc::ReferenceServer server(fc::Driver::Llvmpipe);
    fc::ReferenceOptions o;
    o.time_limit_seconds = 1.0;
    const fc::ReferenceRun run = server.run(kScene, o);
    CHECK(run.status != fc::ReferenceRun::Status::Ok);
  }
}

TEST_CASE("compare's exit code tells a reference fault (3) from bad input (2) and bad arguments (2)",
          "[conformance][fault]") {
  const std::string exe = FL_FIXEDLIGHT_EXE;
  const auto exit_code = [](const std::string& command) {
    const int status = std::system((command + " > /dev/null 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  {
    FakeReference crash("kill -SEGV $$");
    CHECK(exit_code(exe + " compare " + kScene.string()) == 3);  // the input was fine
  }
  const fs::path bad = fs::temp_directory_path() / ("fl-bad-" + std::to_string(getpid()) + ".scn");
  std::ofstream(bad) << "glBegin(GL_TRIANGLES;\n";
  CHECK(exit_code(exe + " compare " + bad.string()) == 2);
  fs::remove(bad);
  // Seconds and seeds are checked: NaN, infinity and negative limits, and seeds past 2^64 - 1.
  for (const char* limit : {"nan", "inf", "-1", "1e308"})
    CHECK(exit_code(exe + " compare " + kScene.string() + " --time-limit " + limit) == 2);
  CHECK(exit_code(exe + " stress --cases 1 --seed -1") == 2);
  CHECK(exit_code(exe + " stress --cases 1 --seed 18446744073709551616") == 2);
}

TEST_CASE("Mesa's settings inherited by the parent do not reach the reference, and the run says so",
          "[conformance][fault]") {
  // GALLIUM_NOOP=1 made the reference draw nothing, and the engine got the verdict "fail".
  setenv("GALLIUM_NOOP", "1", 1);
  setenv("MESA_EXTENSION_OVERRIDE", "-GL_ARB_color_buffer_float", 1);
  fc::CompareOptions options;
  const fc::SceneComparison c = fc::compare_scene(kScene, options);
  unsetenv("GALLIUM_NOOP");
  unsetenv("MESA_EXTENSION_OVERRIDE");
  INFO(c.reason);
  CHECK(c.verdict == fc::Verdict::Pass);
  CHECK(c.reference_env.removed == std::vector<std::string>{"GALLIUM_NOOP", "MESA_EXTENSION_OVERRIDE"});
  CHECK(c.reference_env.set == std::vector<std::string>{"GALLIUM_DRIVER=llvmpipe"});
  CHECK(fc::reference_setting("LP_NUM_THREADS=1"));
  CHECK_FALSE(fc::reference_setting("FIXEDLIGHT_JOBS=2"));
}

TEST_CASE("a reference that closes its output and hangs, or leaves children behind, is stopped at the time limit",
          "[conformance][fault]") {
  // It closed stdout, then slept: the parent waited for it for ever after the end of its output.
  FakeReference hang("exec >&-\nsleep 30 &\nsleep 30");
  const auto [run, seconds] = run_with_one_second_limit();
  CHECK(run.status == fc::ReferenceRun::Status::TimedOut);
  CHECK(seconds < 10.0);  // not the 30 s of its sleep (a bound, not a timing measurement)
  // Its children went with it: the whole process group is killed.
  CHECK(std::system("pgrep -f '^sleep 30$' > /dev/null") != 0);
}

TEST_CASE("a reference result whose sizes do not add up is refused before it is read", "[conformance][fault]") {
  // A well-formed header and a 64x64 frame with 4 colour bytes: read past its end before.
  const fs::path crafted = fs::temp_directory_path() / ("fl-crafted-" + std::to_string(getpid()) + ".bin");
  {
    std::ofstream out(crafted, std::ios::binary);
    const auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    const auto u64 = [&](uint64_t v) { out.write(reinterpret_cast<const char*>(&v), 8); };
    const auto str = [&](const std::string& s) { u64(s.size()); out.write(s.data(), static_cast<std::streamsize>(s.size())); };
    u32(0x46524546);  // the result's magic
    u32(0);           // Ok
    str("");
    str("crafted");
    str("1.0");
    u64(0);           // no GL errors
    u64(0);           // no feedback
    u32(1);           // one frame
    u32(64);
    u32(64);
    u64(4);           // 4 colour bytes for 64 x 64 pixels
    u32(0xffffffff);
    u64(0);           // no depth
    u64(0);           // no sums
    u64(0);           // no frame times
  }
  FakeReference liar("cat " + crafted.string());
  const fc::ReferenceRun run = fc::run_reference(kScene, {});
  fs::remove(crafted);
  CHECK(run.status == fc::ReferenceRun::Status::Failed);
  CHECK_THAT(run.message, Catch::Contains("frame 0 is 64x64 with 4 colour bytes"));
  CHECK(run.frames.empty());
}

TEST_CASE("a crafted reference result is read without undefined behaviour, and reported as JSON",
          "[conformance][fault]") {
  // Found by the command-path fuzz target: a pass-through of 3.7e19 converted to uint32_t, and a
  // renderer string that is not UTF-8 made the JSON report throw.
  std::vector<char> bytes;
  auto pod = [&](auto v) {
    const char* p = reinterpret_cast<const char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof v);
  };
  auto str = [&](const std::string& s) {
    pod(uint64_t(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  };
  pod(uint32_t(0x46524546));  // "FERF"
  pod(uint32_t(0));           // Ok
  str("");
  str("bad \xC8\xFF renderer");
  str("1.0");
  pod(uint64_t(0));                                      // errors
  const std::vector<float> fb = {float(GL_PASS_THROUGH_TOKEN), 3.7e19f, float(GL_PASS_THROUGH_TOKEN), -5.0f};
  pod(uint64_t(fb.size()));
  for (float f : fb) pod(f);
  pod(uint32_t(0));  // frames
  pod(uint64_t(0));  // colour sums
  pod(uint64_t(0));  // frame seconds
  const fc::ReferenceRun run = fc::read_reference_result(bytes);
  REQUIRE(run.status == fc::ReferenceRun::Status::Ok);
  REQUIRE(run.feedback.size() == 2);
  CHECK(run.feedback[0].draw_index == UINT32_MAX);
  CHECK(run.feedback[1].draw_index == UINT32_MAX);
  fc::SceneComparison c;
  c.renderer = run.renderer;
  const std::string json = fc::json_text(fc::comparison_json(c));
  CHECK_THAT(json, Catch::Contains("bad \xEF\xBF\xBD"));  // U+FFFD for the bytes that are not UTF-8
}
