// The conformance runner: many scenes, one comparison each, a summary and a report folder.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "fixedlight/conformance/compare.h"
#include "fixedlight/conformance/image_io.h"
#include "fixedlight/conformance/inputs.h"

namespace fl::conformance {

struct RunnerOptions {
  std::vector<Driver> drivers{Driver::Llvmpipe};
  double time_limit_seconds = 120.0;
  int jobs = 1;  // comparisons run at once (each reference is its own child process)
  // The report folder (empty: none). Every comparison gets its pictures there as it finishes
  // (scenes/<scene>.<driver>/, see write_comparison_report); write_report adds the rest.
  std::filesystem::path report_dir;
  // Programs (.c) and traces (.trace) among the scenes become scenes first (inputs.h).
  InputOptions inputs;
};

// Expands folders into their *.scn, *.c and *.trace files (sorted), keeps files as given; throws
// on a path that does not exist.
std::vector<std::filesystem::path> collect_scenes(const std::vector<std::string>& paths);

// What a run calls each of its files in its reports: the file name, or the path as given where
// two files share one (a/x.scn and b/x.scn); and a report folder name unique in the run
// (x.scn -> x, x.c and x.trace kept apart, other characters than letters, digits, '.', '-' and
// '_' replaced by '_', "-2", "-3", ... where still equal).
struct ReportNames {
  std::vector<std::string> shown, folders;
};
ReportNames report_names(const std::vector<std::filesystem::path>& scenes);

// `--shard K/N`: the scenes at positions K-1, K-1+N, K-1+2N, ... of the list: a deterministic
// split for CI matrices (every scene in exactly one of the N shards).
std::vector<std::filesystem::path> shard(const std::vector<std::filesystem::path>& scenes, int k, int n);

struct RunSummary {
  std::vector<SceneComparison> results;
  std::size_t passed = 0, failed = 0, known_defects = 0, errors = 0;
  std::vector<std::string> report_errors;  // report files that could not be written
  bool ok() const { return failed == 0 && errors == 0 && report_errors.empty(); }
};

// Runs every scene under every driver, `options.jobs` at a time; the results keep the order
// (driver, then scene). `progress` is called after each comparison, one call at a time.
RunSummary run_scenes(const std::vector<std::filesystem::path>& scenes, const RunnerOptions& options,
                      const std::function<void(const SceneComparison&, std::size_t done, std::size_t total)>&
                          progress = {});

void print_summary(std::ostream& os, const RunSummary& s);
// Writes index.html (html_report), summary.txt, summary.json and one JSON per scene and driver
// into the folder.
void write_report(const std::filesystem::path& dir, const RunSummary& s);

// A report folder a run writes: locked against other runs (a lock file .NAME.lock beside it), the
// new report written into a fresh folder beside it (staging()), and swapped in whole by commit()
// (renameat2 RENAME_EXCHANGE), so that a reader never sees two runs' results mixed and no stale
// file of an earlier run stays. Without commit() the staging folder is removed. Throws
// std::runtime_error naming the folder when another run holds it.
//
// Only an empty folder or one an earlier report made (it holds .fixedlight-report) is replaced,
// never one that holds an input of the run (`inputs`): replacing removes all it holds. A
// symbolic link given is followed to its folder. Staging folders a killed run left are removed;
// on SIGTERM, SIGINT or SIGHUP the staging folder and the lock go.
class ReportFolder {
 public:
  explicit ReportFolder(const std::filesystem::path& target, const std::vector<std::filesystem::path>& inputs = {});
  ~ReportFolder();
  ReportFolder(const ReportFolder&) = delete;
  ReportFolder& operator=(const ReportFolder&) = delete;
  const std::filesystem::path& staging() const { return staging_; }
  void commit();

 private:
  std::filesystem::path target_, staging_, lock_path_;
  std::optional<RemovedOnSignal> staging_guard_, lock_guard_;
  int lock_fd_ = -1;
  bool committed_ = false;
};
// The report's static HTML page: no script or style from outside, pictures by relative path from
// the report folder `dir` (those of run_scenes's comparisons, scenes/<scene>.<driver>/).
std::string html_report(const RunSummary& s, const std::filesystem::path& dir);
// Every figure of every comparison, as one JSON document (what summary.json holds).
nlohmann::json summary_json(const RunSummary& s);
// JUnit XML for CI: one test case per scene, driver and frame (pixels), and one per scene and
// driver for its vertices and GL errors; known reference defects pass with a note.
std::string junit_xml(const RunSummary& s);

}  // namespace fl::conformance
