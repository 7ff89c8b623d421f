// Importing an apitrace trace (fixedlight import): apitrace's binary format read natively, so that
// every float is the one the program passed, and its GL calls fed to the same ProgramStream as a
// recording, so that a trace and a recording of one program give the same scene.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace fl::scenes {

struct TraceImportOptions {
  int first_frame = 0;   // frames kept: [first_frame, last_frame]
  int last_frame = -1;   // -1: every frame
};

struct TraceImportResult {
  bool ok = false;
  std::string message;     // why not: a truncated or corrupt file, a core-profile or GLES trace, calls not supported
  std::string scene_text;
  int frames = 0;
};

TraceImportResult import_trace(const std::filesystem::path& trace, const TraceImportOptions& options = {});

}  // namespace fl::scenes
