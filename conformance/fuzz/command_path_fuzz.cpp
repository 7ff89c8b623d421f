// libFuzzer target for the whole command path: scene text through the parser, the replay, the
// engine in its three arithmetics, the vertex, colour-sum, pixel and GL-error diffs, known-defect
// recognition and both report formats, against a reference stub; and reference-result bytes (the
// child's wire format) through the reader that validates them, into the same comparison. Built by
// tools/fuzz.sh with clang, ASan and UBSan.
//
// The input is one of:
//  * a reference result: bytes that begin with the wire format's magic "FERF". They are read as
//    the reference's answer for a fixed lit scene (fuzz/reference_result_scene.scn) and compared
//    with the engine.
//  * scene text: anything else. The reference stub is the engine's own float run, turned into a
//    reference result and then changed by a few bits taken from the input (a colour an ulp off, a
//    token dropped, a pixel changed, an error added), so that the pass, fail and recognition paths
//    all run.
//
// What may happen: a scene that does not parse (ParseError naming a line inside the text), a run
// past its time limit (TimeLimitExceeded), a documented refusal (std::runtime_error: a window too
// large for memory). A crash, a sanitizer report, a hang, memory past -rss_limit_mb, or any other
// exception (std::logic_error such as std::out_of_range, std::bad_alloc) is a finding.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "fixedlight/conformance/compare.h"
#include "fixedlight/conformance/engine_backend.h"
#include "fixedlight/conformance/reference.h"
#include "fixedlight/conformance/replay.h"
#include "fixedlight/scenes/parser.h"
#include "parse_limits.h"

namespace fc = fl::conformance;

namespace {

// Small windows and arrays, as the parser's fuzz target: an input costs milliseconds.
fl::scenes::Scene parse(std::string_view text) {
  fl::scenes::detail::ParseLimits limits;
  limits.max_array_elements = std::size_t{1} << 16;
  limits.max_total_array_bytes = std::size_t{4} << 20;
  return fl::scenes::detail::parse_scene(text, "fuzz.scn", limits);
}

// The comparison runs the engine several times (float, spec, llvmpipe flavour, each defect's
// variation): a scene that lights more vertices than this is only replayed once, so that one
// input costs well under a second under the sanitizers.
constexpr uint64_t kMaxComparedVertices = 2000;
constexpr double kSecondsPerRun = 1.0;

// The engine's float run as a reference would report it; nothing when the scene is too big to
// compare quickly.
std::optional<fc::ReferenceRun> stub_reference(const fl::scenes::Scene& scene, uint64_t bits) {
  fc::EngineOptions eo;
  eo.feedback_pass_vbo = true;
  eo.time_limit_seconds = kSecondsPerRun;
  const auto run = fc::run_engine<fl::Arithmetic::Float>(scene, eo);
  if (run.lit_vertices > kMaxComparedVertices) return std::nullopt;
  fc::ReferenceRun ref;
  ref.status = fc::ReferenceRun::Status::Ok;
  ref.renderer = "stub";
  ref.version = "stub";
  ref.errors = run.log.errors;
  ref.feedback = run.feedback;
  for (const auto& f : run.frames) {
    fc::Frame fr;
    fr.width = f.width;
    fr.height = f.height;
    fr.rgba.resize(std::size_t(f.width) * f.height * 4);
    for (int y = 0; y < f.height; ++y)  // the engine's row 0 is the top, OSMesa's the bottom
      std::memcpy(&fr.rgba[std::size_t(y) * f.width * 4], &f.rgba8[f.index(0, f.height - 1 - y) * 4],
                  std::size_t(f.width) * 4);
    if (f.has_depth) {
      fr.depth.resize(std::size_t(f.width) * f.height);
      for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) fr.depth[std::size_t(y) * f.width + x] = f.depth[f.index(x, f.height - 1 - y)];
    }
    ref.frames.push_back(std::move(fr));
  }
  // Changes chosen by the input's bits.
  switch (bits % 6) {
    case 1:  // a colour an ulp off
      for (auto& item : ref.feedback)
        if (item.count > 0) {
          item.v[0].color.x = std::nextafter(item.v[0].color.x, 2.0f);
          break;
        }
      break;
    case 2:
      if (!ref.feedback.empty()) ref.feedback.pop_back();
      break;
    case 3:
      if (!ref.frames.empty() && !ref.frames[0].rgba.empty()) ref.frames[0].rgba[(bits >> 8) % ref.frames[0].rgba.size()] ^= 0x40;
      break;
    case 4:
      if (!ref.errors.empty()) ref.errors[(bits >> 8) % ref.errors.size()] = fl::GLError::InvalidOperation;
      break;
    case 5:  // colour sums a little off, where the scene asks for them
      for (std::size_t k = 0; k < run.lit_vertices && k < 64; ++k) ref.color_sums.push_back({0.5f, 0.25f, 0.0f, 1.0f});
      break;
    default:
      break;
  }
  return ref;
}

void compare(const fl::scenes::Scene& scene, const fc::ReferenceRun& ref, uint64_t bits) {
  fc::CompareOptions options;
  options.driver = (bits >> 3) & 1 ? fc::Driver::Softpipe : fc::Driver::Llvmpipe;
  options.time_limit_seconds = kSecondsPerRun;
  options.keep_images = (bits >> 4) & 1;
  const fc::SceneComparison c = fc::compare_with_reference(scene.path, scene, ref, options);
  std::ostringstream text;
  fc::print_comparison(text, c);
  const std::string json = fc::json_text(fc::comparison_json(c));
  if (text.str().empty() || json.empty()) __builtin_trap();
}

uint64_t hash(const uint8_t* data, std::size_t size) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const uint64_t bits = hash(data, size);
  try {
    if (text.substr(0, 4) == "FERF") {
      static const fl::scenes::Scene fixed = fl::scenes::load_scene(FL_FUZZ_RESULT_SCENE);
      const fc::ReferenceRun ref = fc::read_reference_result(std::vector<char>(text.begin(), text.end()));
      // A result that does not add up is refused whole, with a reason.
      if (ref.status == fc::ReferenceRun::Status::Failed && ref.message.empty()) __builtin_trap();
      compare(fixed, ref, bits);
      return 0;
    }
    const fl::scenes::Scene scene = parse(text);
    // Kept small: the window and the geometry, so that one input costs milliseconds.
    if (std::size_t(scene.window_width) * scene.window_height > 128 * 128) return 0;
    if (const auto ref = stub_reference(scene, bits)) compare(scene, *ref, bits);
  } catch (const fl::scenes::ParseError& e) {
    const std::ptrdiff_t lines = 1 + std::count(text.begin(), text.end(), '\n');
    if (std::ptrdiff_t(e.where().line) > lines) __builtin_trap();
  } catch (const fc::TimeLimitExceeded&) {
  } catch (const std::logic_error&) {
    __builtin_trap();  // out_of_range, length_error, invalid_argument: a bug, not an input's fault
  } catch (const std::bad_alloc&) {
    __builtin_trap();
  } catch (const std::runtime_error&) {
    // a documented refusal
  }
  return 0;
}
