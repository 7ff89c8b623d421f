// The conformance runner.
#include "fixedlight/conformance/runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <map>
#include <set>
#include <mutex>
#include <thread>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "fixedlight/conformance/image_io.h"
#include "markup.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace fl::conformance {

std::vector<std::filesystem::path> collect_scenes(const std::vector<std::string>& paths) {
  std::vector<std::filesystem::path> out;
  for (const std::string& p : paths) {
    const std::filesystem::path path(p);
    if (std::filesystem::is_directory(path)) {
      std::vector<std::filesystem::path> found;
      for (const auto& e : std::filesystem::directory_iterator(path))
        if (e.is_regular_file() && (e.path().extension() == ".scn" || e.path().extension() == ".c" ||
                                    e.path().extension() == ".trace"))
          found.push_back(e.path());
      // Only the folder itself: a folder of folders (`conform scenes`) names none, and says so.
      if (found.empty())
        throw std::runtime_error(p + ": no .scn, .c or .trace file in this folder (subfolders are not searched: "
                                     "name them)");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else if (std::filesystem::is_regular_file(path)) {
      out.push_back(path);
    } else {
      std::error_code ec;
      throw std::runtime_error(p + (std::filesystem::exists(path, ec)
                                        ? ": not a regular file or a folder (a FIFO, a device or a socket): scenes are "
                                          "read from regular files"
                                        : ": no such scene file or folder"));
    }
  }
  return out;
}

std::vector<std::filesystem::path> shard(const std::vector<std::filesystem::path>& scenes, int k, int n) {
  std::vector<std::filesystem::path> out;
  for (std::size_t i = 0; i < scenes.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(n)) == k - 1) out.push_back(scenes[i]);
  return out;
}

ReportNames report_names(const std::vector<std::filesystem::path>& scenes) {
  std::map<std::string, int> same_name;
  for (const auto& scene : scenes) ++same_name[scene.filename().string()];
  ReportNames out;
  std::set<std::string> taken;
  for (const auto& scene : scenes) {
    const std::string shown =
        same_name[scene.filename().string()] > 1 ? scene.generic_string() : scene.filename().string();
    std::string base = shown.ends_with(".scn") ? shown.substr(0, shown.size() - 4) : shown;
    for (char& ch : base)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-' && ch != '_') ch = '_';
    std::string folder = base;
    for (int n = 2; !taken.insert(folder).second; ++n) folder = base + "-" + std::to_string(n);
    out.shown.push_back(shown);
    out.folders.push_back(folder);
  }
  return out;
}

RunSummary run_scenes(const std::vector<std::filesystem::path>& scenes, const RunnerOptions& options,
                      const std::function<void(const SceneComparison&, std::size_t, std::size_t)>& progress) {
  struct Job {
    Driver driver;
    const std::filesystem::path* scene;
    std::size_t index;  // in `scenes`
  };
  std::vector<Job> jobs;
  for (Driver d : options.drivers)
    for (std::size_t k = 0; k < scenes.size(); ++k) jobs.push_back({d, &scenes[k], k});
  const ReportNames names = report_names(scenes);
  RunSummary s;
  s.results.resize(jobs.size());
  PreparedInputs inputs(options.inputs);
  std::mutex mutex;  // guards the summary's counters, report errors and the progress callback
  std::size_t done = 0;
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      CompareOptions o;
      o.driver = jobs[i].driver;
      o.time_limit_seconds = options.time_limit_seconds;
      o.keep_images = !options.report_dir.empty();
      SceneComparison c;
      try {
        const std::filesystem::path scene = inputs.scene_for(*jobs[i].scene);
        if (scene != *jobs[i].scene) o.source = *jobs[i].scene;
        c = compare_scene(scene, o);
      } catch (const InputError& e) {
        c.scene = jobs[i].scene->string();
        c.scene_name = jobs[i].scene->filename().string();
        c.driver = o.driver;
        c.verdict = Verdict::Error;
        c.reason = e.what();
      }
      c.scene_name = names.shown[jobs[i].index];
      c.report_name = names.folders[jobs[i].index];
      // Every comparison's pictures, written now so that the frames of a whole run are never
      // held at once.
      std::string report_error;
      if (o.keep_images) {
        try {
          write_comparison_report(options.report_dir / "scenes" / report_folder_name(c), c);
        } catch (const std::exception& e) {
          report_error = e.what();
        }
      }
      c.engine_images.clear();
      c.reference_images.clear();
      const std::lock_guard<std::mutex> lock(mutex);
      if (!report_error.empty()) s.report_errors.push_back(report_error);
      switch (c.verdict) {
        case Verdict::Pass: ++s.passed; break;
        case Verdict::Fail: ++s.failed; break;
        case Verdict::KnownDefect: ++s.known_defects; break;
        case Verdict::Error: ++s.errors; break;
      }
      s.results[i] = std::move(c);
      ++done;
      if (progress) progress(s.results[i], done, jobs.size());
    }
  };
  const int threads = std::max(1, std::min<int>(options.jobs, static_cast<int>(jobs.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return s;
}

void print_summary(std::ostream& os, const RunSummary& s) {
  std::size_t w = 5;
  for (const SceneComparison& c : s.results) w = std::max(w, c.scene_name.size());
  os << fmt::format("{:<{}} {:<9} {:>8} {:>9} {:>11} {:>10} {:>4}  {}\n", "scene", w, "driver", "vertices", "pixels",
                    "max vertex", "identical", "LSB", "status");
  for (const SceneComparison& c : s.results) {
    const ComparisonFigures f = figures(c);
    const std::string share = f.pixels_compared() ? fmt::format("{:.4f}%", 100.0 * f.identical_share()) : "-";
    const std::string lsb = f.pixels_compared() ? fmt::format("{}", f.max_lsb) : "-";
    os << fmt::format("{:<{}} {:<9} {:>8} {:>9} {:>11.3e} {:>10} {:>4}  {}\n", c.scene_name, w, driver_name(c.driver),
                      f.vertices, f.pixels, f.max_vertex_error, share, lsb, status_text(c));
  }
  // The reasons, failures apart from the listed reference defects.
  auto list = [&](const char* title, auto keep) {
    bool any = false;
    for (const SceneComparison& c : s.results) {
      if (!keep(c.verdict)) continue;
      if (!any) os << "\n" << title << ":\n";
      any = true;
      os << fmt::format("  {} ({}): {}\n", c.scene_name, driver_name(c.driver), c.reason);
    }
  };
  list("Failures and errors", [](Verdict v) { return v == Verdict::Fail || v == Verdict::Error; });
  list("Known reference defects (listed in conformance/known_defects.json)",
       [](Verdict v) { return v == Verdict::KnownDefect; });
  os << fmt::format("\n{} comparisons: {} pass, {} known reference defects, {} fail, {} errors\n", s.results.size(),
                    s.passed, s.known_defects, s.failed, s.errors);
}

void write_report(const std::filesystem::path& dir, const RunSummary& s) {
  std::filesystem::create_directories(dir);
  for (const SceneComparison& c : s.results)
    write_file_atomically(dir / (report_folder_name(c) + ".json"), json_text(comparison_json(c)));
  write_file_atomically(dir / "summary.json", json_text(summary_json(s)));
  std::ostringstream text;
  print_summary(text, s);
  write_file_atomically(dir / "summary.txt", text.str());
  write_file_atomically(dir / "index.html", html_report(s, dir));
}

nlohmann::json summary_json(const RunSummary& s) {
  nlohmann::json summary;
  summary["passed"] = s.passed;
  summary["failed"] = s.failed;
  summary["known_defects"] = s.known_defects;
  summary["errors"] = s.errors;
  summary["results"] = nlohmann::json::array();
  for (const SceneComparison& c : s.results) summary["results"].push_back(comparison_json(c));
  return summary;
}


std::string junit_xml(const RunSummary& s) {
  struct Case {
    std::string classname, name, failure, error, note, skipped;
    double seconds = 0.0;
  };
  std::vector<Case> cases;
  for (const SceneComparison& c : s.results) {
    const std::string classname = fmt::format("conformance.{}", driver_name(c.driver));
    // A scene by its stem (x for x.scn), a program or trace by its whole name (x.c, x.trace).
    const std::string stem =
        c.scene_name.ends_with(".scn") ? c.scene_name.substr(0, c.scene_name.size() - 4) : c.scene_name;
    bool pixels_failed = false;
    for (const PixelDiff& p : c.pixels) pixels_failed = pixels_failed || !p.pass();
    Case v{classname, stem + " vertices", "", "", "", "", c.reference_seconds + c.engine_seconds};
    if (c.verdict == Verdict::Error) v.error = c.reason;
    else if (c.verdict == Verdict::Fail && !pixels_failed) v.failure = c.reason;
    else if (c.verdict == Verdict::KnownDefect) v.note = "known reference defect: " + c.reason;
    else if (const std::string nc = not_comparable_summary(c); !nc.empty()) v.note = nc;
    cases.push_back(v);
    for (const PixelDiff& p : c.pixels) {
      Case f{classname, fmt::format("{} frame {}", stem, p.frame), "", "", "", "", 0.0};
      if (!p.comparable()) {
        f.skipped = p.verdict_line();  // "not comparable: uses GL_TEXTURE_2D"
      } else if (!p.pass()) {
        const std::string what = p.verdict_line();
        if (c.verdict == Verdict::KnownDefect) f.note = "known reference defect: " + what;
        else f.failure = what;
      }
      cases.push_back(f);
    }
  }
  std::size_t failures = 0, errors = 0;
  for (const Case& k : cases) failures += !k.failure.empty(), errors += !k.error.empty();
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += fmt::format("<testsuites tests=\"{}\" failures=\"{}\" errors=\"{}\">\n", cases.size(), failures, errors);
  xml += fmt::format("  <testsuite name=\"fixedlight conform\" tests=\"{}\" failures=\"{}\" errors=\"{}\">\n",
                     cases.size(), failures, errors);
  for (const Case& k : cases) {
    xml += fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3f}\"", escaped_markup(k.classname),
                       escaped_markup(k.name), k.seconds);
    if (k.failure.empty() && k.error.empty() && k.note.empty() && k.skipped.empty()) {
      xml += "/>\n";
      continue;
    }
    xml += ">\n";
    if (!k.failure.empty()) xml += fmt::format("      <failure message=\"{}\"/>\n", escaped_markup(k.failure));
    if (!k.error.empty()) xml += fmt::format("      <error message=\"{}\"/>\n", escaped_markup(k.error));
    if (!k.note.empty()) xml += fmt::format("      <system-out>{}</system-out>\n", escaped_markup(k.note));
    if (!k.skipped.empty()) xml += fmt::format("      <skipped message=\"{}\"/>\n", escaped_markup(k.skipped));
    xml += "    </testcase>\n";
  }
  xml += "  </testsuite>\n</testsuites>\n";
  return xml;
}

namespace {

constexpr const char* kReportMarker = ".fixedlight-report";

// The folder a report goes to: a symbolic link the user gave is followed to the folder it names
// (the link stays), and a name such as "." or "out/" becomes the folder's own path, so that the
// staging folder and the lock sit beside it.
std::filesystem::path report_target(const std::filesystem::path& given) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(given, ec);
  if (ec) p = given;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(p, ec))) {
    const std::filesystem::path resolved = std::filesystem::canonical(p, ec);
    if (!ec) p = resolved;
  }
  p = p.lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "out/" -> "out"
  return p;
}

}  // namespace

ReportFolder::ReportFolder(const std::filesystem::path& given, const std::vector<std::filesystem::path>& inputs)
    : target_(report_target(given)) {
  const std::filesystem::path parent = target_.parent_path();
  const std::string name = target_.filename().string();
  const std::string shown = given.string();
  if (name.empty() || name == "." || name == ".." || target_ == target_.root_path())
    throw std::runtime_error(shown + ": cannot write the report there: name a folder of its own");
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  const auto st = std::filesystem::symlink_status(target_, ec);
  if (std::filesystem::exists(st)) {
    if (!std::filesystem::is_directory(st))
      throw std::runtime_error(shown + ": cannot write the report: it is a file, not a folder");
    // Only a folder an earlier report made (its marker file) or an empty one is replaced: the
    // swap removes everything the old folder holds.
    const bool empty = std::filesystem::is_empty(target_, ec);
    if (!empty && !std::filesystem::exists(target_ / kReportMarker, ec))
      throw std::runtime_error(shown + ": cannot write the report there: the folder exists, holds files, and is not "
                               "a fixedlight report folder (no " + std::string(kReportMarker) +
                               " in it); replacing it would delete them: name a new or empty folder");
  }
  // Nor one that holds an input of this run (a report folder the scenes were put in).
  for (const std::filesystem::path& in : inputs) {
    const std::filesystem::path abs = std::filesystem::weakly_canonical(in, ec);
    if (ec) continue;
    const auto rel = abs.lexically_relative(target_);
    if (!rel.empty() && *rel.begin() != "..")
      throw std::runtime_error(shown + ": cannot write the report there: it holds " + in.string() +
                               ", an input of this run, which replacing the folder would delete");
  }
  lock_path_ = parent / ("." + name + ".lock");
  lock_fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (lock_fd_ < 0) throw std::runtime_error(shown + ": cannot lock the report folder: " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error(shown + ": another fixedlight run is writing this report folder");
  }
  // Staging folders a run killed by SIGKILL left (no run holds the lock now): removed.
  for (const auto& e : std::filesystem::directory_iterator(parent, ec))
    if (e.path().filename().string().rfind("." + name + ".new-", 0) == 0) std::filesystem::remove_all(e.path(), ec);
  std::string templ = (parent / ("." + name + ".new-XXXXXX")).string();
  if (!::mkdtemp(templ.data())) {
    const int err = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error(shown + ": cannot write the report: " + std::strerror(err));
  }
  staging_ = templ;
  // Removed, with the lock, if SIGTERM, SIGINT or SIGHUP ends the run.
  staging_guard_.emplace(staging_, RemovedOnSignal::Kind::Tree);
  lock_guard_.emplace(lock_path_);
  write_output(staging_ / kReportMarker, "A folder fixedlight conform/compare --report wrote; the next report replaces it whole.\n");
}

void ReportFolder::commit() {
  std::error_code ec;
  if (std::filesystem::exists(target_)) {
    // Both folders swapped in one step; the old report, now under the staging name, goes.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0)
      throw std::runtime_error(target_.string() + ": cannot replace the report: " + std::strerror(errno));
  } else if (::rename(staging_.c_str(), target_.c_str()) != 0) {
    throw std::runtime_error(target_.string() + ": cannot write the report: " + std::strerror(errno));
  }
  committed_ = true;
  std::filesystem::remove_all(staging_, ec);  // the old report, or nothing
}

ReportFolder::~ReportFolder() {
  std::error_code ec;
  if (!committed_ && !staging_.empty()) std::filesystem::remove_all(staging_, ec);
  staging_guard_.reset();
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());  // still holding it: a run that opened it already was refused
    ::close(lock_fd_);
  }
  lock_guard_.reset();
}

}  // namespace fl::conformance
