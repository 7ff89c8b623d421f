// The parent side of the recording layer: run the program with it preloaded, read what it says.
#include "fixedlight/scenes/record.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

#include "child_process.h"
#include "fixedlight/scenes/events.h"
#include "fixedlight/scenes/parser.h"

#ifndef FL_RECORD_LIB
#define FL_RECORD_LIB "libfl-record.so"
#endif

namespace fl::scenes {

namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A private directory, removed with everything in it.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base && *base ? base : "/tmp") + "/fixedlight-record-XXXXXX";
    if (mkdtemp(templ.data())) path = templ;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) std::filesystem::remove_all(path, ec);
  }
};

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

}  // namespace

std::filesystem::path recording_layer() {
  if (const char* e = std::getenv("FIXEDLIGHT_RECORD_LIB"); e && *e) return e;
  return FL_RECORD_LIB;
}

RecordResult record_program(const RecordOptions& options) {
  RecordResult result;
  if (options.command.empty()) {
    result.message = "no program to record";
    return result;
  }
  // The events are checked before the program runs, so that a mistake in them is named at once.
  EventScript script;
  if (!options.events.empty()) {
    try {
      script = load_events(options.events);
    } catch (const std::exception& e) {
      result.message = e.what();
      return result;
    }
  }
  // Frames: --frames, else the events file's `frames N`, else every frame until the events have
  // been played through (0 tells the layer so), else (no events file) the first frame.
  const int frames = options.frames.value_or(script.frames.value_or(options.events.empty() ? 1 : 0));

  const std::filesystem::path layer = recording_layer();
  if (!std::filesystem::exists(layer)) {
    result.message = "the recording layer " + layer.string() + " is missing (build the fl-record target)";
    return result;
  }
  TempDir dir;
  if (dir.path.empty()) {
    result.message = "cannot make a temporary directory";
    return result;
  }
  const std::filesystem::path scene = dir.path / "scene.scn", status = dir.path / "status";
  const std::string described = options.described_as.empty() ? join(options.command, " ") : options.described_as;
  std::string header = "Recorded by fixedlight record from " + described + ": frames " +
                       std::to_string(options.first_frame) +
                       (frames > 0 ? " to " + std::to_string(options.first_frame + frames - 1) + " of its run"
                                   : " on, until its events were played through");
  if (!options.events.empty()) header += ", events from " + options.events.filename().string();
  header +=
      ".\nWhat GL saw: the program's own GL calls with the values it passed (GLU's as the GL calls GLU makes,\n"
      "GLUT's shapes as the GLUT calls), display lists written where they are called, client arrays\n"
      "copied when a draw reads them; glutMainLoop ran reshape, display, the events, the idle function\n"
      "and the timers on a virtual clock (16 ms a frame).";

  detail::ChildOptions co;
  co.argv = options.command;
  co.working_directory = options.working_directory;
  co.time_limit_seconds = options.time_limit_seconds;
  std::string preload = layer.string();
  if (const char* p = std::getenv("LD_PRELOAD"); p && *p) preload += std::string(" ") + p;
  co.set_environment = {"LD_PRELOAD=" + preload,
                        "FL_RECORD_OUTPUT=" + scene.string(),
                        "FL_RECORD_STATUS=" + status.string(),
                        "FL_RECORD_FRAMES=" + std::to_string(frames > 0 ? options.first_frame + frames : 0),
                        "FL_RECORD_FIRST_FRAME=" + std::to_string(options.first_frame),
                        "FL_RECORD_HEADER=" + header,
                        "GALLIUM_DRIVER=llvmpipe"};
  if (!options.events.empty())
    co.set_environment.push_back("FL_RECORD_EVENTS=" + std::filesystem::absolute(options.events).string());
  co.unset_environment = {"DISPLAY", "WAYLAND_DISPLAY"};  // no window system is needed, nor used
  const detail::ChildResult run = detail::run_child(co);
  result.program_output = run.output;
  if (!run.started) {
    result.message = run.start_error;
    return result;
  }

  // What the layer said, line by line.
  bool started = false, done = false;
  std::string error;
  std::vector<std::string> unsupported_order;
  std::map<std::string, std::string> counts;
  std::istringstream lines(read_text(status));
  for (std::string line; std::getline(lines, line);) {
    const std::size_t tab = line.find('\t');
    const std::string kind = line.substr(0, tab), rest = tab == std::string::npos ? "" : line.substr(tab + 1);
    if (kind == "started") started = true;
    else if (kind == "done") done = true, result.frames = std::atoi(rest.c_str());
    else if (kind == "error") error = rest;
    else if (kind == "animated") result.animated = true;
    else if (kind == "unsupported") unsupported_order.push_back(rest);
    else if (kind == "count") {
      const std::size_t t = rest.rfind('\t');
      counts[rest.substr(0, t)] = rest.substr(t + 1);
    }
  }
  const std::string ended = detail::describe_end(run, options.time_limit_seconds);
  if (!unsupported_order.empty()) {
    result.message = "the program calls what fixedlight does not support:";
    for (const std::string& name : unsupported_order) {
      auto it = counts.find(name);
      result.message += "\n  " + unsupported_call_message(name) + " (" +
                        (it != counts.end() ? it->second + (it->second == "1" ? " call" : " calls")
                                            : std::string("called before the program ended by ") + ended) +
                        ")";
    }
    return result;
  }
  if (!error.empty()) {
    result.message = "the recording stopped: " + error;
    return result;
  }
  if (run.timed_out) {
    result.message = "the program ran past the time limit of " + ended.substr(std::string("the time limit of ").size()) +
                     " and was stopped; nothing was written";
    return result;
  }
  if (run.signalled) {
    result.message = "the program crashed (" + ended + ") before its last frame; nothing was written";
    return result;
  }
  if (!started) {
    result.message = run.exit_code != 0
                         ? "the program ended (" + ended + ") before it started GLUT"
                         : "the program ended (" + ended +
                               ") without starting GLUT: is it a GLUT program, dynamically linked against libglut?";
    return result;
  }
  if (!done) {
    result.message = "the program ended (" + ended + ") before the recording was complete";
    return result;
  }
  result.scene_text = read_text(scene);
  try {
    (void)parse_scene(result.scene_text, described);
  } catch (const ParseError& e) {
    result.message = std::string("the program draws with what the scene language cannot take: ") + e.what();
    return result;
  }
  result.ok = true;
  return result;
}

CompileResult compile_program(const std::filesystem::path& source, const std::filesystem::path& executable,
                              double time_limit_seconds) {
  CompileResult r;
  detail::ChildOptions co;
  const char* cc = std::getenv("CC");
  co.argv = {cc && *cc ? cc : "cc", "-o", executable.string(), source.string()};
  if (const char* flags = std::getenv("FIXEDLIGHT_CFLAGS")) {
    std::istringstream words(flags);
    for (std::string w; words >> w;) co.argv.push_back(w);
  }
  for (const char* lib : {"-lglut", "-lGLU", "-lGL", "-lm"}) co.argv.emplace_back(lib);
  co.time_limit_seconds = time_limit_seconds;
  const detail::ChildResult run = detail::run_child(co);
  if (run.started && !run.timed_out && !run.signalled && run.exit_code == 0) {
    r.ok = true;
    return r;
  }
  r.message = source.string() + " does not compile (" + join(co.argv, " ") + ": " +
              detail::describe_end(run, time_limit_seconds) + ")";
  if (!run.output.empty()) r.message += ":\n" + run.output;
  return r;
}

}  // namespace fl::scenes
