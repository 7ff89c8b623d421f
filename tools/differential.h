// Random differential testing: a seeded generator of ordinary, valid scenes (every lighting,
// material, light-model and colour-material setting, culling, polygon modes, depth functions,
// point sizes and line widths, every primitive through glBegin/glEnd and vertex arrays, GLUT
// shapes, several frames; nothing deliberately degenerate), each compared on the chosen drivers,
// and every failure cut down to a short reproducer by deleting statements (delta debugging).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fixedlight/conformance/compare.h"

namespace fl::tools {

// The scene for one seed: the same text for the same seed on every machine (the generator draws
// from its own splitmix64 stream, not from the standard library's distributions). One statement
// per line, so that a reproducer can be cut line by line.
std::string generate_scene(uint64_t seed);

// Whether every glBegin of the statement lines is closed by a glEnd before the next glBegin:
// a cut-down candidate is still an ordinary scene.
bool balanced(const std::vector<std::string>& lines);

// Delta debugging (Zeller's ddmin) over the statement lines of `lines` that are not `fixed`:
// the smallest subset found, in order, for which `still_fails` holds. `still_fails` is called on
// candidate texts only (never on the input, which the caller knows fails); `budget` bounds the
// number of calls. A glBegin..glEnd block is first tried as one unit, then every line alone.
std::vector<std::string> minimise_lines(const std::vector<std::string>& lines, const std::vector<bool>& fixed,
                                        const std::function<bool(const std::vector<std::string>&)>& still_fails,
                                        int budget = 400);

struct DifferentialOptions {
  uint64_t first_seed = 1, last_seed = 100;
  std::vector<conformance::Driver> drivers{conformance::Driver::Llvmpipe, conformance::Driver::Softpipe};
  bool minimise = true;
  std::filesystem::path out_dir;  // reproducers of failures are written here (nothing when empty)
  double time_limit_seconds = 60.0;
};

struct DifferentialCase {
  uint64_t seed = 0;
  conformance::Driver driver = conformance::Driver::Llvmpipe;
  conformance::Verdict verdict = conformance::Verdict::Error;
  std::string reason;
  std::string defect;                 // the known defect named, if any
  std::vector<std::string> also;      // the defects named with it (pairs, triples, a signature)
  std::string reproducer;             // the cut-down scene of a failure
  std::size_t reproducer_statements = 0;
  std::filesystem::path written;      // where the reproducer was written
};

struct DifferentialSummary {
  std::vector<DifferentialCase> cases;
  struct PerDriver {
    std::size_t scenes = 0, pass = 0, known = 0, fail = 0, error = 0;
  };
  PerDriver llvmpipe, softpipe;
  double seconds = 0.0;
};

// Generates, compares and (with `minimise`) cuts down every failure; `progress` gets one line per
// case as it ends.
DifferentialSummary run_differential(const DifferentialOptions& options,
                                     const std::function<void(const DifferentialCase&)>& progress = {});

}  // namespace fl::tools
