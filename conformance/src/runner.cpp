// The conformance runner.
#include "fixedlight/conformance/runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "fixedlight/conformance/image_io.h"

namespace fl::conformance {

std::vector<std::filesystem::path> collect_scenes(const std::vector<std::string>& paths) {
  std::vector<std::filesystem::path> out;
  for (const std::string& p : paths) {
    const std::filesystem::path path(p);
    if (std::filesystem::is_directory(path)) {
      std::vector<std::filesystem::path> found;
      for (const auto& e : std::filesystem::directory_iterator(path))
        if (e.is_regular_file() && e.path().extension() == ".scn") found.push_back(e.path());
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else if (std::filesystem::is_regular_file(path)) {
      out.push_back(path);
    } else {
      throw std::runtime_error(p + ": no such scene file or folder");
    }
  }
  return out;
}

namespace {

std::string report_stem(const SceneComparison& c) {
  return fmt::format("{}.{}", std::filesystem::path(c.scene_name).stem().string(), driver_name(c.driver));
}

}  // namespace

RunSummary run_scenes(const std::vector<std::filesystem::path>& scenes, const RunnerOptions& options,
                      const std::function<void(const SceneComparison&, std::size_t, std::size_t)>& progress) {
  RunSummary s;
  const std::size_t total = scenes.size() * options.drivers.size();
  for (Driver d : options.drivers) {
    for (const auto& scene : scenes) {
      CompareOptions o;
      o.driver = d;
      o.time_limit_seconds = options.time_limit_seconds;
      o.keep_images = !options.report_dir.empty();
      s.results.push_back(compare_scene(scene, o));
      SceneComparison& c = s.results.back();
      // Pictures for every comparison that did not pass, written now so that the frames of a
      // whole run are never held at once.
      if (o.keep_images && c.verdict != Verdict::Pass) {
        try {
          write_comparison_report(options.report_dir / "scenes" / report_stem(c), c);
        } catch (const std::exception& e) {
          s.report_errors.push_back(e.what());
        }
      }
      c.engine_images.clear();
      c.reference_images.clear();
      switch (c.verdict) {
        case Verdict::Pass: ++s.passed; break;
        case Verdict::Fail: ++s.failed; break;
        case Verdict::KnownDefect: ++s.known_defects; break;
        case Verdict::Error: ++s.errors; break;
      }
      if (progress) progress(c, s.results.size(), total);
    }
  }
  return s;
}

void print_summary(std::ostream& os, const RunSummary& s) {
  os << fmt::format("{:<44} {:<9} {:>8} {:>11} {:>9}  {}\n", "scene", "driver", "vertices", "max colour",
                    "max ulps", "status");
  for (const SceneComparison& c : s.results) {
    const VertexDiff& d = c.float_diff;
    os << fmt::format("{:<44} {:<9} {:>8} {:>11.3e} {:>9.0f}  {}\n", c.scene_name, driver_name(c.driver), d.vertices,
                      std::max({d.stats[kR].max_abs, d.stats[kG].max_abs, d.stats[kB].max_abs, d.stats[kA].max_abs}),
                      std::max({d.stats[kR].max_ulps, d.stats[kG].max_ulps, d.stats[kB].max_ulps, d.stats[kA].max_ulps}),
                      c.verdict == Verdict::Pass ? std::string("pass")
                                                 : std::string(verdict_name(c.verdict)) + ": " + c.reason);
  }
  os << fmt::format("{} comparisons: {} pass, {} known reference defects, {} fail, {} errors\n", s.results.size(),
                    s.passed, s.known_defects, s.failed, s.errors);
}

void write_report(const std::filesystem::path& dir, const RunSummary& s) {
  std::filesystem::create_directories(dir);
  nlohmann::json all = nlohmann::json::array();
  for (const SceneComparison& c : s.results) {
    const nlohmann::json j = comparison_json(c);
    all.push_back(j);
    write_file_atomically(dir / (report_stem(c) + ".json"), j.dump(2) + "\n");
  }
  nlohmann::json summary;
  summary["passed"] = s.passed;
  summary["failed"] = s.failed;
  summary["known_defects"] = s.known_defects;
  summary["errors"] = s.errors;
  summary["results"] = all;
  write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
  std::ostringstream text;
  print_summary(text, s);
  write_file_atomically(dir / "summary.txt", text.str());
}

}  // namespace fl::conformance
