// fixedlight stress: a fixed seed's cases hold every invariant, the generator is deterministic,
// and every case ever written out by it (scenes/stress/) stays a passing regression test.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fixedlight/conformance/stress.h"
#include "fixedlight/conformance/tolerance.h"

namespace fc = fl::conformance;

TEST_CASE("stress: a seed gives the same cases every time, and different seeds differ", "[conformance][stress]") {
  for (int i : {0, 7, 123}) {
    CHECK(fc::make_stress_case(1, i).scene_text() == fc::make_stress_case(1, i).scene_text());
    CHECK(fc::make_stress_case(1, i).scene_text() != fc::make_stress_case(2, i).scene_text());
  }
}

TEST_CASE("stress: 600 cases of seed 1 hold every invariant, OSMesa sampled", "[conformance][stress]") {
  fc::StressOptions o;
  o.seed = 1;
  o.cases = 600;
  o.osmesa_every = 60;
  const fc::StressReport r = fc::run_stress(o);
  for (const auto& f : r.failures) FAIL_CHECK("case " << f.index << " [" << f.invariant << "] " << f.detail);
  CHECK(r.ok());
  // The run must have exercised what it claims: each class of vertex, the fast kernel, the
  // monotonicity check and the reference.
  CHECK(r.well.count > 1000);
  CHECK(r.ill.count > 0);
  CHECK(r.extreme.count > 0);
  CHECK(r.defect.count > 0);
  CHECK(r.extreme.bins[8] > 0);  // non-finite results from extreme input, clamped safely
  CHECK(r.fast_kernel_draws > 0);
  CHECK(r.monotonic_checks > 50);
  CHECK(r.thread_checks > 5);
  CHECK(r.osmesa_cases == 10);
  CHECK(r.well.max <= fc::kStressScaledUlps.value);
  WARN("well-conditioned float error: max " << r.well.max << " epsilons of the term scale over " << r.well.count
                                            << " channels");
}

TEST_CASE("stress: every case written out in scenes/stress/ holds every invariant now", "[conformance][stress]") {
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(FL_STRESS_DIR)) {
    if (e.path().extension() != ".scn") continue;
    ++files;
    fc::StressReport r;
    fc::check_stress_file(e.path(), r);
    INFO(e.path().filename().string());
    for (const auto& f : r.failures) FAIL_CHECK("[" << f.invariant << "] " << f.detail);
    CHECK(r.vertices > 0);
  }
  CHECK(files >= 3);
}

namespace {

// Runs a command line, returning its exit code and its standard output.
std::pair<int, std::string> run(const std::string& command) {
  std::string out;
  FILE* p = popen((command + " 2>/dev/null").c_str(), "r");
  if (!p) return {-1, out};
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace

TEST_CASE("stress --check: a written case is checked again from the command line", "[conformance][stress]") {
  const std::string exe = FL_FIXEDLIGHT_EXE;
  const std::string kept = std::string(FL_STRESS_DIR) + "/stress_1_1423515_bound.scn";
  const auto [ok_code, ok_out] = run(exe + " stress --check " + kept);
  CHECK(ok_code == 0);
  CHECK(ok_out.find("every invariant holds") != std::string::npos);
  // A case that does not parse is bad input: exit 2, named.
  const std::filesystem::path bad = std::filesystem::temp_directory_path() / ("fl_stress_bad_" + std::to_string(getpid()) + ".scn");
  std::ofstream(bad) << "glBegin(GL_TRIANGLES;\n";
  const auto [bad_code, bad_out] = run(exe + " stress --check " + bad.string());
  CHECK(bad_code == 2);
  std::filesystem::remove(bad);
  // A missing file is refused by the argument check, exit 2.
  CHECK(run(exe + " stress --check /nonexistent/case.scn").first == 2);
}
