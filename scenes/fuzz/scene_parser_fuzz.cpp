// libFuzzer target: any bytes as scene text. The parser must either return a Scene or throw a
// ParseError naming file:line:column; anything else (another exception, a crash, a sanitizer
// report, a hang, memory past -rss_limit_mb) is a finding. Built by tools/fuzz.sh with clang.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fixedlight/scenes/parser.h"
#include "parse_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // The default limits' logic with smaller numbers (as the parser's tests lower them), so that an
  // input declaring a maximal array costs megabytes, not half a gigabyte, and fuzzing stays fast.
  fl::scenes::detail::ParseLimits limits;
  limits.max_array_elements = std::size_t{1} << 20;
  limits.max_total_array_bytes = std::size_t{16} << 20;
  try {
    const fl::scenes::Scene scene = fl::scenes::detail::parse_scene(text, "fuzz.scn", limits);
    // A scene that parses is self-consistent: every frame ends inside the call list.
    for (std::size_t end : scene.frame_ends)
      if (end > scene.calls.size()) __builtin_trap();
  } catch (const fl::scenes::ParseError& e) {
    // Errors name a place in the text: a line no further than the text has lines.
    const std::ptrdiff_t lines = 1 + std::count(text.begin(), text.end(), '\n');
    if (std::ptrdiff_t(e.where().line) > lines) __builtin_trap();
  }
  return 0;
}
