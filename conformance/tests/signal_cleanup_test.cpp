// What a signal leaves behind: SIGTERM, SIGINT and SIGHUP remove the temporary files of outputs
// being written and the scratch files and folder of `fixedlight random` (after kill -9 they stay).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "fixedlight/conformance/image_io.h"

namespace fc = fl::conformance;
namespace fs = std::filesystem;

namespace {

fs::path private_folder(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// The test runner handles these signals itself; a forked child starts from the defaults, as a
// program of its own would.
void reset_signals() {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) signal(sig, SIG_DFL);
}

}  // namespace

TEST_CASE("a scratch file and a folder with all it holds, registered, are gone after SIGTERM, SIGINT and SIGHUP",
          "[conformance][signals]") {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    const fs::path base = private_folder("fl-signal");
    const fs::path folder = base / "scratch", file = base / "loose.scn", kept = base / "kept.txt";
    const fs::path inside = folder / "scene.scn", deeper = folder / "sub" / "frame.png";
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      reset_signals();
      fs::create_directories(folder / "sub");
      std::ofstream(file) << "glClear(GL_COLOR_BUFFER_BIT);\n";
      std::ofstream(inside) << "glClear(GL_COLOR_BUFFER_BIT);\n";
      std::ofstream(deeper) << "not a png\n";
      std::ofstream(kept) << "not registered\n";
      const fc::RemovedOnSignal folder_guard(folder, fc::RemovedOnSignal::Kind::Tree);
      const fc::RemovedOnSignal file_guard(file);
      raise(sig);
      _exit(0);  // not reached: the signal ends the process
    }
    int status = 0;
    REQUIRE(waitpid(child, &status, 0) == child);
    CHECK(WIFSIGNALED(status));  // the signal still ends it, as if no handler were there
    if (WIFSIGNALED(status)) CHECK(WTERMSIG(status) == sig);
    CHECK_FALSE(fs::exists(file));
    CHECK_FALSE(fs::exists(folder));
    CHECK(fs::exists(kept));  // only what was registered
    fs::remove_all(base);
  }
}

TEST_CASE("a guard that ends before the signal removes nothing", "[conformance][signals]") {
  const fs::path base = private_folder("fl-signal-done");
  const fs::path file = base / "done.txt";
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    reset_signals();
    std::ofstream(file) << "finished\n";
    { const fc::RemovedOnSignal guard(file); }
    raise(SIGTERM);
    _exit(0);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  CHECK(fs::exists(file));
  fs::remove_all(base);
}

TEST_CASE("fixedlight random stopped by SIGTERM leaves no scratch folder or scene behind", "[conformance][signals]") {
  // It used to leave /tmp/fixedlight-differential-PID with the scene it was comparing.
  const fs::path tmp = private_folder("fl-random-tmp");
  const fs::path out = tmp.parent_path() / ("fl-random-out-" + std::to_string(getpid()));
  fs::remove_all(out);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    setenv("TMPDIR", tmp.c_str(), 1);
    const std::string out_arg = out.string();
    execl(FL_FIXEDLIGHT_EXE, FL_FIXEDLIGHT_EXE, "random", "--seeds", "1-100000", "--driver", "both", "--out",
          out_arg.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until it compares: its scratch folder exists.
  bool started = false;
  for (int i = 0; i < 300 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& e : fs::directory_iterator(tmp)) started = started || e.path().filename().string().rfind("fixedlight-random-", 0) == 0;
  }
  CHECK(started);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // into a comparison
  kill(child, SIGTERM);
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  CHECK(WIFSIGNALED(status));
  std::size_t left = 0;
  for (const auto& e : fs::recursive_directory_iterator(tmp)) {
    UNSCOPED_INFO("left behind: " << e.path());
    ++left;
  }
  CHECK(left == 0);
  if (fs::exists(out))  // reproducers are written whole or not at all: no temporary in it either
    for (const auto& e : fs::directory_iterator(out)) CHECK(e.path().filename().string()[0] != '.');
  fs::remove_all(tmp);
  fs::remove_all(out);
}
