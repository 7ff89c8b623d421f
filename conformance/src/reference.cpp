// The parent side of the reference: spawn fl-reference, enforce the time limit, read the result.
#include "fixedlight/conformance/reference.h"
#include "fixedlight/raster/machine.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <GL/gl.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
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
    if (!reference_setting(v)) env.push_back(v);
  }
  const std::vector<std::string> set = reference_environment(driver).set;
  env.insert(env.end(), set.begin(), set.end());
  return env;
}

}  // namespace

bool reference_setting(std::string_view variable) {
  // Mesa's and its drivers' settings: GALLIUM_NOOP=1 or MESA_EXTENSION_OVERRIDE would change the
  // reference, and the engine would get the blame.
  for (std::string_view prefix : {"GALLIUM_", "MESA_", "LP_", "LIBGL_", "DRAW_", "GALLIVM_", "SOFTPIPE_", "TGSI_",
                                  "NIR_", "ST_DEBUG", "OSMESA_"})
    if (variable.starts_with(prefix)) return true;
  return false;
}

ReferenceEnvironment reference_environment(Driver driver) {
  ReferenceEnvironment r;
  if (driver == Driver::Softpipe) {
    // softpipe's LLVM draw path crashes in feedback on this Mesa; tgsi_exec is the target anyway.
    r.set = {"GALLIUM_DRIVER=softpipe", "DRAW_USE_LLVM=0"};
  } else {
    r.set = {"GALLIUM_DRIVER=llvmpipe"};
  }
  for (char** e = environ; *e; ++e) {
    const std::string v = *e;
    if (!reference_setting(v)) continue;
    if (std::find(r.set.begin(), r.set.end(), v) == r.set.end()) r.removed.push_back(v.substr(0, v.find('=')));
  }
  std::sort(r.removed.begin(), r.removed.end());
  return r;
}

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
        draw = raster::marked_draw(it.pass_through);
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

namespace {

// Starts the reference executable with `args` (after its path) in the driver's environment,
// with `fa`'s descriptors; the pid, or -1 with `message` set.
pid_t spawn_child(const std::vector<std::string>& args_after_exe, Driver driver, posix_spawn_file_actions_t* fa,
                  std::string* message) {
  const std::string exe = reference_executable();
  std::vector<std::string> args = {exe};
  args.insert(args.end(), args_after_exe.begin(), args_after_exe.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env = child_environment(driver);
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  // A process group of its own: a time-out kills the child and anything it started.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const int rc = posix_spawn(&pid, exe.c_str(), fa, &attr, argv.data(), envp.data());
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    *message = "cannot start the reference executable " + exe + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

// `seconds` after `start`, held to a range the clock can represent (a time limit given as 1e300
// or infinity is simply no limit in practice).
std::chrono::steady_clock::time_point deadline_after(std::chrono::steady_clock::time_point start, double seconds) {
  const double held = std::isnan(seconds) ? 0.0 : std::clamp(seconds, 0.0, 1e9);
  return start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(held));
}

// Reads from `fd` into `into` until it holds `want` bytes (SIZE_MAX: until end of file), the
// descriptor closes, or `deadline` passes.
enum class ReadEnd { Complete, Closed, TimedOut };
ReadEnd read_until(int fd, std::chrono::steady_clock::time_point deadline, std::size_t want, std::vector<char>& into) {
  char chunk[1 << 16];
  while (into.size() < want) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) return ReadEnd::TimedOut;
    pollfd pfd{fd, POLLIN, 0};
    const int pr = poll(&pfd, 1, static_cast<int>(left * 1000.0) + 1);
    if (pr <= 0) continue;  // interrupted or not yet: the deadline decides
    const ssize_t k = read(fd, chunk, std::min<std::size_t>(sizeof chunk, want - into.size()));
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return ReadEnd::Closed;
    into.insert(into.end(), chunk, chunk + k);
  }
  return ReadEnd::Complete;
}

// What a child that timed out or was killed by a signal is reported as; false where it was not.
bool report_abnormal_end(bool timed_out, int status, double time_limit_seconds, ReferenceRun& run) {
  if (timed_out) {
    run.status = ReferenceRun::Status::TimedOut;
    run.message = "the reference did not finish within " + std::to_string(time_limit_seconds) + " s";
    return true;
  }
  if (status >= 0 && WIFSIGNALED(status)) {
    run.status = ReferenceRun::Status::Crashed;
    run.message = std::string("the reference crashed: signal ") + std::to_string(WTERMSIG(status)) + " (" +
                  strsignal(WTERMSIG(status)) + ")";
    return true;
  }
  return false;
}

// The most a child's result may hold (frames of the largest window a scene may have, its
// feedback and sums): a child that floods its output is stopped there.
constexpr std::size_t kMaxResultBytes = std::size_t{2} << 30;

// Waits for `pid` to end until `deadline`; false if it still runs then.
bool wait_until(pid_t pid, std::chrono::steady_clock::time_point deadline, int* status) {
  for (int pause_us = 100;;) {
    const pid_t r = waitpid(pid, status, WNOHANG);
    if (r == pid) return true;
    if (r < 0 && errno != EINTR) return true;  // not our child any more: nothing to wait for
    if (std::chrono::steady_clock::now() >= deadline) return false;
    usleep(static_cast<useconds_t>(pause_us));
    pause_us = std::min(pause_us * 2, 20000);
  }
}

// Kills the child's whole process group (the child and anything it started) and waits for the
// child's end, its wait status into `status`.
void kill_group(pid_t pid, int* status) {
  kill(-pid, SIGKILL);
  while (waitpid(pid, status, 0) < 0 && errno == EINTR) {
  }
}

// The child's result (the wire format of reference_child.cpp) into `run`; `status` is the
// child's wait status, for the message of a result that does not parse (-1 when it still runs).
void parse_result(const std::vector<char>& bytes, int status, ReferenceRun& run) {
  try {
    wire::Reader r(bytes);
    if (r.pod<uint32_t>() != 0x46524546) throw std::runtime_error("not a reference result");
    run.status = static_cast<ReferenceRun::Status>(r.pod<uint32_t>());
    run.message = r.str();
    if (run.status != ReferenceRun::Status::Ok) return;
    run.renderer = r.str();
    run.version = r.str();
    for (uint32_t e : r.vec<uint32_t>()) run.errors.push_back(static_cast<GLError>(e));
    const std::vector<float> fb = r.vec<float>();
    // Parsed, the tokens take up to six times their floats' bytes (a point is 9 floats, 36 bytes,
    // and one FeedbackItem), and the engine's runs hold as much again: a polygon of millions of
    // vertices is refused here while memory is left, not parsed until it runs out.
    if (!raster::fits_in_memory(fb.size() * sizeof(float) * 6 * 2)) {
      run = ReferenceRun{};
      run.status = ReferenceRun::Status::BadInput;
      run.message = "the reference's feedback holds " + std::to_string(fb.size()) +
                    " floats, which parsed and compared would take more than half of the memory available: too "
                    "large to compare (`render` draws it without feedback)";
      return;
    }
    std::string error;
    run.feedback = parse_feedback(fb, &error);
    if (!error.empty()) {
      run.status = ReferenceRun::Status::Failed;
      run.message = error;
      return;
    }
    const uint32_t frames = r.pod<uint32_t>();
    for (uint32_t k = 0; k < frames; ++k) {
      Frame f;
      f.width = r.pod<int32_t>();
      f.height = r.pod<int32_t>();
      f.rgba = r.vec<uint8_t>();
      f.depth = r.vec<uint32_t>();
      // Every size the child reports is checked before anything reads by it (a 64x64 frame with
      // 4 colour bytes was read past its end).
      const bool size_ok = f.width > 0 && f.height > 0 && f.width <= 16384 && f.height <= 16384;
      const std::size_t pixels = size_ok ? std::size_t(f.width) * std::size_t(f.height) : 0;
      if (!size_ok || f.rgba.size() != pixels * 4 || (!f.depth.empty() && f.depth.size() != pixels))
        throw std::runtime_error("frame " + std::to_string(k) + " is " + std::to_string(f.width) + "x" +
                                 std::to_string(f.height) + " with " + std::to_string(f.rgba.size()) +
                                 " colour bytes and " + std::to_string(f.depth.size()) + " depth values");
      run.frames.push_back(std::move(f));
    }
    const std::vector<float> sums = r.vec<float>();
    for (std::size_t k = 0; k + 3 < sums.size(); k += 4)
      run.color_sums.push_back({sums[k], sums[k + 1], sums[k + 2], sums[k + 3]});
    run.frame_seconds = r.vec<double>();
  } catch (const std::bad_alloc&) {
    run = ReferenceRun{};
    run.status = ReferenceRun::Status::BadInput;  // the input's size, not the reference's fault
    run.message = "out of memory reading the reference's result: the scene needs more memory than this machine can "
                  "give (the limits are in the README, under \"Limits and exit codes\")";
  } catch (const std::exception& e) {
    run.status = ReferenceRun::Status::Failed;
    run.feedback.clear();  // nothing of a result that does not add up is used
    run.frames.clear();
    run.color_sums.clear();
    run.message = std::string("reading the reference result: ") + e.what() +
                  (status >= 0 && WIFEXITED(status) ? " (exit code " + std::to_string(WEXITSTATUS(status)) + ")" : "");
  }
}

}  // namespace

ReferenceRun read_reference_result(const std::vector<char>& bytes) {
  ReferenceRun run;
  parse_result(bytes, -1, run);
  return run;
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
  // A relative name that begins with '-' would be read as an option: "./" in front of it.
  std::string scene_arg = scene_file.string();
  if (!scene_arg.empty() && scene_arg.front() == '-') scene_arg = "./" + scene_arg;
  std::vector<std::string> args = {scene_arg};
  if (!options.feedback) args.push_back("--no-feedback");
  if (!options.frames) args.push_back("--no-frames");
  if (options.bench_repeats > 0) {
    args.push_back("--bench");
    args.push_back(std::to_string(options.bench_repeats));
  }
  const pid_t pid = spawn_child(args, options.driver, &fa, &run.message);
  posix_spawn_file_actions_destroy(&fa);
  close(out[1]);
  if (pid < 0) {
    close(out[0]);
    return run;
  }

  std::vector<char> bytes;
  const auto deadline = deadline_after(start, options.time_limit_seconds);
  const ReadEnd end = read_until(out[0], deadline, kMaxResultBytes, bytes);
  bool timed_out = end == ReadEnd::TimedOut;
  close(out[0]);
  if (end == ReadEnd::Complete) {  // the limit reached: a child that floods its output
    int status = 0;
    kill_group(pid, &status);
    run.status = ReferenceRun::Status::Failed;
    run.message = "the reference wrote more than 2 GiB, more than any scene's result holds";
    return run;
  }
  // A child that closed its output can still hang: its end is waited for until the same
  // deadline, then its whole process group is killed.
  int status = 0;
  if (!timed_out) timed_out = !wait_until(pid, deadline, &status);
  if (timed_out) kill_group(pid, &status);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report_abnormal_end(timed_out, status, options.time_limit_seconds, run)) return run;
  parse_result(bytes, status, run);
  return run;
}

// ---- ReferenceServer ------------------------------------------------------------------------

ReferenceServer::~ReferenceServer() {
  int status = 0;
  stop(false, &status);
}

bool ReferenceServer::start(std::string* message) {
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
    *message = std::string("socketpair: ") + std::strerror(errno);
    return false;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, sv[1], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&fa, sv[1], STDOUT_FILENO);
  const pid_t pid = spawn_child({"--serve"}, driver_, &fa, message);
  posix_spawn_file_actions_destroy(&fa);
  close(sv[1]);
  if (pid < 0) {
    close(sv[0]);
    return false;
  }
  pid_ = pid;
  socket_ = sv[0];
  ++started_;
  return true;
}

void ReferenceServer::stop(bool kill_it, int* status) {
  *status = -1;
  if (pid_ < 0) return;
  if (kill_it) kill(-pid_, SIGKILL);
  close(socket_);  // end of the requests: a serving child exits
  socket_ = -1;
  // One that does not within a few seconds is killed with its process group.
  if (!wait_until(pid_, std::chrono::steady_clock::now() + std::chrono::seconds(5), status)) kill_group(pid_, status);
  pid_ = -1;
}

ReferenceRun ReferenceServer::run(const std::filesystem::path& scene_file, const ReferenceOptions& options) {
  ReferenceRun run;
  const auto start_time = std::chrono::steady_clock::now();
  ++scenes_;
  int status = -1;
  if (pid_ >= 0 && served_by_child_ >= kScenesPerChild) stop(false, &status);
  if (pid_ < 0) {
    if (!start(&run.message)) return run;
    served_by_child_ = 0;
  }
  ++served_by_child_;
  // The request. MSG_NOSIGNAL: a child that died must not take this process down with SIGPIPE.
  const std::string path = scene_file.string();
  wire::Writer req;
  req.pod<uint32_t>(wire::kRequestMagic);
  req.pod<uint32_t>((options.feedback ? wire::kRequestFeedback : 0u) | (options.frames ? wire::kRequestFrames : 0u));
  req.pod<int32_t>(options.bench_repeats);
  req.str(path);
  const auto& rb = req.bytes();
  for (std::size_t done = 0; done < rb.size();) {
    const ssize_t k = send(socket_, rb.data() + done, rb.size() - done, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      stop(true, &status);
      run.status = ReferenceRun::Status::Crashed;
      run.message = "the reference child stopped reading requests";
      return run;
    }
    done += static_cast<std::size_t>(k);
  }
  // The answer: uint64 length, then the result, within the time limit.
  const auto deadline = deadline_after(start_time, options.time_limit_seconds);
  std::vector<char> head, bytes;
  ReadEnd end = read_until(socket_, deadline, sizeof(uint64_t), head);
  if (end == ReadEnd::Complete) {
    uint64_t length = 0;
    std::memcpy(&length, head.data(), sizeof length);
    if (length > kMaxResultBytes) {  // a length no scene's result has: the child is not trusted
      stop(true, &status);
      run.status = ReferenceRun::Status::Failed;
      run.message = "the reference child announced " + std::to_string(length) + " bytes, more than any scene's result holds";
      return run;
    }
    bytes.reserve(std::min<uint64_t>(length, uint64_t(1) << 24));  // grows as it comes
    end = read_until(socket_, deadline, length, bytes);
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  if (end != ReadEnd::Complete) {
    stop(end == ReadEnd::TimedOut, &status);
    if (report_abnormal_end(end == ReadEnd::TimedOut, status, options.time_limit_seconds, run)) return run;
    run.status = ReferenceRun::Status::Failed;
    run.message = "the reference child ended before answering" +
                  (status >= 0 && WIFEXITED(status) ? " (exit code " + std::to_string(WEXITSTATUS(status)) + ")"
                                                    : std::string());
    return run;
  }
  parse_result(bytes, -1, run);
  return run;
}

}  // namespace fl::conformance
