// Numerical stress: random lighting states and vertices, deterministic per seed, with the
// extremes weighted in, each run through the engine's spec mode (the truth), its generic float
// mode and its fast kernel, and a sample through OSMesa. Invariants per case:
//  - no crash, and every colour after GL's clamp is finite and in [0, 1], whatever the input;
//  - a finite, well-formed case gives finite unclamped colours in the spec mode;
//  - the float results do not depend on specialisation (fast kernel vs generic), batch split or
//    thread count (every 50th case, or rarer in long runs, its vertices repeated past the
//    kernel's threading threshold);
//  - more light never gives less colour (a light added with non-negative colours);
//  - the float error against the spec mode stays inside kStressScaledUlps where the equation is
//    well-conditioned (tolerance.h); elsewhere it is measured into histograms.
// A case that breaks one is written out as a scene file (reduced to the vertex that breaks it).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fixedlight/scenes/scene.h"

namespace fl::conformance {

// One generated case as scene text: the set-up calls, then one glBegin(GL_POINTS) draw per
// vertex group. `extreme`: some input is at float's limits (huge or tiny coordinates, scales of
// 1e+-20, singular modelviews, w near 0, zero, denormal or huge normals, infinite input, zero or
// huge attenuation, a light at the vertex or 1e30 away); the error bound is not claimed for it.
struct StressCase {
  uint64_t seed = 0;
  int index = 0;
  bool extreme = false;
  bool nonnegative = true;  // every light and material colour >= 0: the monotonicity check applies
  int free_light = -1;      // a light left disabled, for the monotonicity check (-1: none)
  // A known reference defect the state triggers (known_defects.json), where the float mode
  // follows Mesa rather than the spec: its error is measured apart.
  std::string known_defect;
  std::vector<std::string> features;  // the extremes and edge cases it contains, by name
  std::string setup;                  // scene text up to the modelview: lights, materials, model
  std::string modelview;              // its glLoadMatrixf, after the lights (their positions are eye coordinates)
  std::vector<std::string> vertices;  // one "glNormal3*(...); glVertex4*(...);" line per vertex
  // The scene; `only`: just these vertices; `extra_setup`: more calls after the case's own set-up,
  // before the modelview.
  std::string scene_text(const std::vector<std::size_t>& only = {}, const std::string& extra_setup = {}) const;
};

StressCase make_stress_case(uint64_t seed, int index);

// Error histogram: bins of the float error in float epsilons of the term scale.
struct StressHistogram {
  static constexpr std::array<double, 8> kUpper = {0.5, 1, 2, 4, 16, 64, 1024, 1e300};  // last: above 1024
  std::array<uint64_t, 9> bins{};  // kUpper's bins, then non-finite
  double max = 0.0;
  uint64_t count = 0;
  void add(double scaled_ulps);
};

struct StressFailure {
  int index = 0;
  std::string invariant;  // "finite", "clamped", "specialisation", "batch", "threads", "monotonic", "bound", "osmesa"
  std::string detail;
  int vertex = -1;        // the case's vertex it concerns, when one does (its only draw's index)
  std::filesystem::path scene;  // the case written out (empty without an output folder)
};

struct StressReport {
  uint64_t seed = 0;
  int cases = 0, extreme_cases = 0, osmesa_cases = 0, osmesa_explained = 0;
  uint64_t vertices = 0, ill_conditioned_vertices = 0, fast_kernel_draws = 0, monotonic_checks = 0, thread_checks = 0;
  uint64_t nonfinite_float = 0, nonfinite_spec = 0;  // unclamped colours, any input
  StressHistogram well, ill, extreme, defect;  // float-mode errors: bounded; the others measured
  double osmesa_max_difference = 0.0;                // float mode vs the reference, sampled cases
  std::vector<StressFailure> failures;
  double seconds = 0.0;
  bool ok() const { return failures.empty(); }
  double cases_per_second() const { return seconds > 0 ? double(cases) / seconds : 0.0; }
};

struct StressOptions {
  uint64_t seed = 1;
  int cases = 1000;
  double seconds = 0.0;   // stop after this long, if > 0 (whichever of cases and seconds comes first)
  int osmesa_every = 50;  // every N-th case also through OSMesa softpipe (0: never)
  std::filesystem::path out_dir;  // failing cases as scene files (empty: not written)
  int threads = 0;                // worker threads (0: one per core)
};

// How often the thread-count check runs: every 50th case, and at most about 1000 times a run.
int stress_thread_check_every(int cases);

// Checks one case's invariants; failures are appended to `report` (with index `index`); the
// thread-count check runs where index is a multiple of thread_check_every (0: never).
void check_stress_scene(const scenes::Scene& scene, const StressCase* generated, int index, StressReport& report,
                        int thread_check_every = 50);

// Checks a case written out by run_stress (its header comment carries the case's flags): the
// regression test of every case in scenes/stress/.
void check_stress_file(const std::filesystem::path& file, StressReport& report);

// Runs the cases on options.threads workers; `progress` (when given) is called from the calling
// thread about five times a second with the cases done and the failures so far.
StressReport run_stress(const StressOptions& options,
                        const std::function<void(int done, std::size_t failures)>& progress = {});

void print_stress(std::ostream& os, const StressReport& r);
nlohmann::json stress_json(const StressReport& r);

}  // namespace fl::conformance
