// Running another program: with extra environment, in a directory, under a time limit, its
// output collected (bounded). The process gets its own process group, so that a time limit
// stops whatever it started too.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fl::scenes::detail {

struct ChildOptions {
  std::vector<std::string> argv;
  std::vector<std::string> set_environment;    // "NAME=value", replacing NAME if present
  std::vector<std::string> unset_environment;  // NAME
  std::filesystem::path working_directory;     // empty: this one
  double time_limit_seconds = 60.0;
  std::size_t output_limit = std::size_t{64} << 10;  // keep the last this many bytes of stdout + stderr
};

struct ChildResult {
  bool started = false;
  std::string start_error;  // why it could not start
  bool timed_out = false;
  bool signalled = false;
  int signal = 0;
  int exit_code = 0;
  std::string output;       // stdout and stderr, interleaved; the last output_limit bytes
  double seconds = 0.0;
};

ChildResult run_child(const ChildOptions& options);

// "exit code 3", "signal 11 (Segmentation fault)", "the time limit of 60 s"
std::string describe_end(const ChildResult& r, double time_limit_seconds);

}  // namespace fl::scenes::detail
