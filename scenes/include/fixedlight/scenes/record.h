// Real programs in: a GLUT program run under the recording layer (fixedlight record), and a C
// program compiled first (fixedlight compare prog.c). Both end in an ordinary scene file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fl::scenes {

struct RecordOptions {
  std::vector<std::string> command;          // the program and its arguments
  std::filesystem::path working_directory;   // empty: the current one
  std::filesystem::path events;              // empty: none
  std::optional<int> frames;                 // frames to record; default: the events file's `frames N`, else 1 + events
  int first_frame = 0;                       // keep frames [first_frame, first_frame + frames)
  double time_limit_seconds = 60.0;
  std::string described_as;                  // how the header names the program ("light.c"); default: the command
};

struct RecordResult {
  bool ok = false;
  std::string message;       // why not, for !ok: the program's error, the unsupported calls with counts, ...
  std::string scene_text;    // the scene file
  int frames = 0;            // frames recorded
  bool animated = false;     // the program has an idle function or timers: more frames await
  std::string program_output;  // what the program printed (its last 64 KiB)
};

// Runs the command with the recording layer preloaded (no X server needed) and returns the scene
// it drew. Never throws for what the program does; the message says what went wrong.
RecordResult record_program(const RecordOptions& options);

struct CompileResult {
  bool ok = false;
  std::string message;  // the compiler's own message when it failed
};

// Compiles a C program with the system C compiler ($CC, else cc) against GLUT, GLU and libm,
// adding $FIXEDLIGHT_CFLAGS.
CompileResult compile_program(const std::filesystem::path& source, const std::filesystem::path& executable,
                              double time_limit_seconds = 120.0);

// The recording layer (libfl-record.so): $FIXEDLIGHT_RECORD_LIB, else the one built with this
// program.
std::filesystem::path recording_layer();

}  // namespace fl::scenes
