#include "fixedlight/conformance/inputs.h"

#include <unistd.h>

#include <charconv>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include "fixedlight/scenes/record.h"
#include "fixedlight/scenes/trace_import.h"

namespace fl::conformance {

InputKind input_kind(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".c") return InputKind::Program;
  if (ext == ".trace") return InputKind::Trace;
  return InputKind::Scene;
}

FrameRange parse_frame_range(const std::string& text) {
  const auto number = [&](std::string_view s) {
    int v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || p != s.data() + s.size() || v < 0)
      throw std::invalid_argument("--frames " + text + ": expected N or A-B (frames count from 0)");
    return v;
  };
  FrameRange r;
  const std::size_t dash = text.find('-');
  if (dash == std::string::npos) {
    const int n = number(text);
    if (n < 1) throw std::invalid_argument("--frames " + text + ": at least one frame");
    r.last = n - 1;
  } else {
    r.first = number(std::string_view(text).substr(0, dash));
    r.last = number(std::string_view(text).substr(dash + 1));
    if (*r.last < r.first) throw std::invalid_argument("--frames " + text + ": the last frame comes before the first");
  }
  return r;
}

PreparedInputs::PreparedInputs(InputOptions options) : options_(std::move(options)) {}

PreparedInputs::~PreparedInputs() {
  std::error_code ec;
  if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
}

std::filesystem::path PreparedInputs::scene_for(const std::filesystem::path& source) {
  if (input_kind(source) == InputKind::Scene) return source;
  std::unique_lock<std::mutex> lock(mutex_);
  if (auto it = made_.find(source); it != made_.end()) return it->second;
  if (auto it = failed_.find(source); it != failed_.end()) throw InputError(it->second);
  if (dir_.empty()) {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base && *base ? base : "/tmp") + "/fixedlight-inputs-XXXXXX";
    if (!mkdtemp(templ.data())) throw InputError("cannot make a temporary directory for " + source.string());
    dir_ = templ;
  }
  lock.unlock();
  try {
    const std::filesystem::path scene = make(source);
    lock.lock();
    made_[source] = scene;
    return scene;
  } catch (const InputError& e) {
    lock.lock();
    failed_[source] = e.what();
    throw;
  }
}

std::filesystem::path PreparedInputs::make(const std::filesystem::path& source) {
  if (!std::filesystem::is_regular_file(source)) throw InputError(source.string() + ": no such file");
  int n = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    n = ++counter_;
  }
  const std::string stem = std::to_string(n) + "-" + source.stem().string();
  std::string text;
  if (input_kind(source) == InputKind::Program) {
    const std::filesystem::path exe = dir_ / stem;
    const scenes::CompileResult built = scenes::compile_program(source, exe, options_.time_limit_seconds);
    if (!built.ok) throw InputError(built.message);
    scenes::RecordOptions ro;
    ro.command = {exe.string()};
    const std::filesystem::path abs = std::filesystem::absolute(source);
    ro.working_directory = abs.parent_path();  // data files the program opens are found beside it
    ro.time_limit_seconds = options_.time_limit_seconds;
    ro.described_as = source.filename().string();
    std::filesystem::path events = options_.events;
    if (events.empty()) {
      std::filesystem::path beside = source;
      beside.replace_extension(".events");
      if (std::filesystem::exists(beside)) events = beside;
    }
    ro.events = events;
    if (options_.frames) {
      ro.first_frame = options_.frames->first;
      ro.frames = options_.frames->count();
    }
    const scenes::RecordResult r = scenes::record_program(ro);
    if (!r.ok) {
      std::string message = source.string() + ": " + r.message;
      if (!r.program_output.empty()) message += "\nthe program printed:\n" + r.program_output;
      throw InputError(message);
    }
    text = r.scene_text;
  } else {
    scenes::TraceImportOptions io;
    if (options_.frames) {
      io.first_frame = options_.frames->first;
      io.last_frame = options_.frames->last.value_or(-1);
    }
    const scenes::TraceImportResult r = scenes::import_trace(source, io);
    if (!r.ok) throw InputError(r.message);  // it names the trace
    text = r.scene_text;
  }
  const std::filesystem::path scene = dir_ / (stem + source.extension().string() + ".scn");
  std::ofstream out(scene, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw InputError("cannot write " + scene.string());
  return scene;
}

}  // namespace fl::conformance
