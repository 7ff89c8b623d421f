#include "fixedlight/scenes/trace_import.h"

namespace fl::scenes {
TraceImportResult import_trace(const std::filesystem::path& trace, const TraceImportOptions&) {
  TraceImportResult r;
  r.message = trace.string() + ": traces are not read yet";
  return r;
}
}  // namespace fl::scenes
