// The parent side of the reference: spawn fl-reference, enforce the time limit, read the result.
#include "fixedlight/conformance/reference.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <GL/gl.h>

#include <chrono>
#include <cstdlib>
#include <cstring>

#include "wire.h"

extern char** environ;

namespace fl::conformance {

#ifndef FL_REFERENCE_EXE
#define FL_REFERENCE_EXE "fl-reference"
#endif

std::string_view status_name(ReferenceRun::Status s) {
  switch (s) {
    case ReferenceRun::Status::Ok: return "ok";
    case ReferenceRun::Status::BadInput: return "bad input";
    case ReferenceRun::Status::Crashed: return "crashed";
    case ReferenceRun::Status::TimedOut: return "timed out";
    case ReferenceRun::Status::Failed: return "failed";
  }
  return "?";
}

std::string_view driver_name(Driver d) { return d == Driver::Softpipe ? "softpipe" : "llvmpipe"; }

namespace {

std::string reference_executable() {
  if (const char* e = std::getenv("FIXEDLIGHT_REFERENCE")) return e;
  return FL_REFERENCE_EXE;
}

// The child's environment: ours, with the driver selection replaced.
std::vector<std::string> child_environment(Driver driver) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string v = *e;
    if (v.rfind("GALLIUM_DRIVER=", 0) == 0 || v.rfind("DRAW_USE_LLVM=", 0) == 0) continue;
    env.push_back(v);
  }
  if (driver == Driver::Softpipe) {
    // softpipe's LLVM draw path crashes in feedback on this Mesa; tgsi_exec is the target anyway.
    env.push_back("GALLIUM_DRIVER=softpipe");
    env.push_back("DRAW_USE_LLVM=0");
  } else {
    env.push_back("GALLIUM_DRIVER=llvmpipe");
  }
  return env;
}

}  // namespace

std::vector<raster::FeedbackItem<float>> parse_feedback(const std::vector<float>& b, std::string* error) {
  std::vector<raster::FeedbackItem<float>> items;
  std::size_t i = 0;
  uint32_t draw = 0;
  auto vertex = [&](raster::FeedbackItem<float>& it) -> bool {
    if (i + 7 > b.size() || it.count >= 3) return false;
    raster::FeedbackVertex<float>& v = it.v[it.count++];
    v.window = {b[i], b[i + 1], b[i + 2]};
    v.color = {b[i + 3], b[i + 4], b[i + 5], b[i + 6]};
    i += 7;
    return true;
  };
  while (i < b.size()) {
    const float token = b[i++];
    raster::FeedbackItem<float> it;
    it.draw_index = draw;
    bool ok = true;
    if (token == float(GL_PASS_THROUGH_TOKEN)) {
      if (i >= b.size()) ok = false;
      else {
        it.token = raster::FeedbackToken::PassThrough;
        it.pass_through = b[i++];
        draw = static_cast<uint32_t>(it.pass_through);
        it.draw_index = draw;
      }
    } else if (token == float(GL_POINT_TOKEN)) {
      it.token = raster::FeedbackToken::Point;
      ok = vertex(it);
    } else if (token == float(GL_LINE_TOKEN) || token == float(GL_LINE_RESET_TOKEN)) {
      it.token = token == float(GL_LINE_TOKEN) ? raster::FeedbackToken::Line : raster::FeedbackToken::LineReset;
      ok = vertex(it) && vertex(it);
    } else if (token == float(GL_POLYGON_TOKEN)) {
      it.token = raster::FeedbackToken::Polygon;
      if (i >= b.size() || b[i] != 3.0f) {
        ok = false;  // Mesa writes triangles only
      } else {
        ++i;
        ok = vertex(it) && vertex(it) && vertex(it);
      }
    } else {
      ok = false;
    }
    if (!ok) {
      if (error) *error = "malformed feedback buffer at float " + std::to_string(i - 1);
      return items;
    }
    items.push_back(it);
  }
  return items;
}

ReferenceRun run_reference(const std::filesystem::path& scene_file, const ReferenceOptions& options) {
  ReferenceRun run;
  const auto start = std::chrono::steady_clock::now();
  int out[2];
  // Close-on-exec, so that children spawned at the same time by other runner threads do not
  // hold this pipe's write end open (dup2 into the child's stdout clears the flag there).
  if (pipe2(out, O_CLOEXEC) != 0) {
    run.message = std::string("pipe: ") + std::strerror(errno);
    return run;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  posix_spawn_file_actions_addclose(&fa, out[1]);
  const std::string exe = reference_executable();
  std::vector<std::string> args = {exe, scene_file.string()};
  if (!options.feedback) args.push_back("--no-feedback");
  if (!options.frames) args.push_back("--no-frames");
  if (options.bench_repeats > 0) {
    args.push_back("--bench");
    args.push_back(std::to_string(options.bench_repeats));
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env = child_environment(options.driver);
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  close(out[1]);
  if (rc != 0) {
    close(out[0]);
    run.message = "cannot start the reference executable " + exe + ": " + std::strerror(rc);
    return run;
  }

  std::vector<char> bytes;
  bool timed_out = false;
  char chunk[1 << 16];
  for (;;) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double left = options.time_limit_seconds - elapsed;
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd pfd{out[0], POLLIN, 0};
    const int pr = poll(&pfd, 1, static_cast<int>(left * 1000.0) + 1);
    if (pr < 0 && errno == EINTR) continue;
    if (pr == 0) continue;
    const ssize_t k = read(out[0], chunk, sizeof chunk);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    bytes.insert(bytes.end(), chunk, chunk + k);
  }
  close(out[0]);
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (timed_out) {
    run.status = ReferenceRun::Status::TimedOut;
    run.message = "the reference did not finish within " + std::to_string(options.time_limit_seconds) + " s";
    return run;
  }
  if (WIFSIGNALED(status)) {
    run.status = ReferenceRun::Status::Crashed;
    run.message = std::string("the reference crashed: signal ") + std::to_string(WTERMSIG(status)) + " (" +
                  strsignal(WTERMSIG(status)) + ")";
    return run;
  }
  try {
    wire::Reader r(bytes);
    if (r.pod<uint32_t>() != 0x46524546) throw std::runtime_error("not a reference result");
    run.status = static_cast<ReferenceRun::Status>(r.pod<uint32_t>());
    run.message = r.str();
    if (run.status != ReferenceRun::Status::Ok) return run;
    run.renderer = r.str();
    run.version = r.str();
    for (uint32_t e : r.vec<uint32_t>()) run.errors.push_back(static_cast<GLError>(e));
    const std::vector<float> fb = r.vec<float>();
    std::string error;
    run.feedback = parse_feedback(fb, &error);
    if (!error.empty()) {
      run.status = ReferenceRun::Status::Failed;
      run.message = error;
      return run;
    }
    const uint32_t frames = r.pod<uint32_t>();
    for (uint32_t k = 0; k < frames; ++k) {
      Frame f;
      f.width = r.pod<int32_t>();
      f.height = r.pod<int32_t>();
      f.rgba = r.vec<uint8_t>();
      f.depth = r.vec<uint32_t>();
      run.frames.push_back(std::move(f));
    }
    const std::vector<float> sums = r.vec<float>();
    for (std::size_t k = 0; k + 3 < sums.size(); k += 4)
      run.color_sums.push_back({sums[k], sums[k + 1], sums[k + 2], sums[k + 3]});
    run.frame_seconds = r.vec<double>();
  } catch (const std::exception& e) {
    run.status = ReferenceRun::Status::Failed;
    run.message = std::string("reading the reference result: ") + e.what() +
                  (WIFEXITED(status) ? " (exit code " + std::to_string(WEXITSTATUS(status)) + ")" : "");
  }
  return run;
}

}  // namespace fl::conformance
