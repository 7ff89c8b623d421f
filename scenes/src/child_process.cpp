#include "child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string_view>

extern char** environ;

namespace fl::scenes::detail {

ChildResult run_child(const ChildOptions& options) {
  ChildResult r;
  const auto start = std::chrono::steady_clock::now();
  if (options.argv.empty()) {
    r.start_error = "no command";
    return r;
  }
  std::vector<std::string> env;
  const auto replaced = [&](std::string_view entry) {
    const std::string_view name = entry.substr(0, entry.find('='));
    for (const std::string& s : options.set_environment)
      if (std::string_view(s).substr(0, s.find('=')) == name) return true;
    for (const std::string& u : options.unset_environment)
      if (u == name) return true;
    return false;
  };
  for (char** e = environ; *e; ++e)
    if (!replaced(*e)) env.emplace_back(*e);
  for (const std::string& s : options.set_environment) env.push_back(s);

  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) {
    r.start_error = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDERR_FILENO);
  if (!options.working_directory.empty())
    posix_spawn_file_actions_addchdir_np(&fa, options.working_directory.c_str());
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<std::string> args = options.argv;
  std::vector<char*> argv, envp;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0].c_str(), &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  close(out[1]);
  if (rc != 0) {
    close(out[0]);
    r.start_error = "cannot run " + args[0] + ": " + std::strerror(rc);
    return r;
  }
  r.started = true;
  char chunk[1 << 14];
  for (;;) {
    const double left =
        options.time_limit_seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0) {
      r.timed_out = true;
      break;
    }
    pollfd pfd{out[0], POLLIN, 0};
    const int pr = poll(&pfd, 1, static_cast<int>(left * 1000.0) + 1);
    if (pr < 0 && errno == EINTR) continue;
    if (pr == 0) continue;
    const ssize_t k = read(out[0], chunk, sizeof chunk);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    r.output.append(chunk, static_cast<std::size_t>(k));
    if (r.output.size() > 2 * options.output_limit) r.output.erase(0, r.output.size() - options.output_limit);
  }
  close(out[0]);
  if (r.output.size() > options.output_limit) r.output.erase(0, r.output.size() - options.output_limit);
  if (r.timed_out) kill(-pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  // Whatever the program left running in its group goes with it.
  kill(-pid, SIGKILL);
  if (WIFSIGNALED(status)) {
    r.signalled = !r.timed_out;
    r.signal = WTERMSIG(status);
  } else if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string describe_end(const ChildResult& r, double time_limit_seconds) {
  if (!r.started) return r.start_error;
  if (r.timed_out) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", time_limit_seconds);
    return std::string("the time limit of ") + buf + " s";
  }
  if (r.signalled) return "signal " + std::to_string(r.signal) + " (" + strsignal(r.signal) + ")";
  return "exit code " + std::to_string(r.exit_code);
}

}  // namespace fl::scenes::detail
