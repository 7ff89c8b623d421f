// Comparing one scene: both backends, the vertex diff in both arithmetic modes, the GL error
// diff, and the verdict under the tolerance policy and the list of known reference defects.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fixedlight/conformance/attribution.h"
#include "fixedlight/conformance/known_defects.h"
#include "fixedlight/conformance/pixel_diff.h"
#include "fixedlight/conformance/reference.h"
#include "fixedlight/conformance/vertex_diff.h"
#include "fixedlight/scenes/scene.h"

namespace fl::conformance {

struct CompareOptions {
  Driver driver = Driver::Llvmpipe;
  // The file the user named when the scene was made from it (a program or a trace): the
  // comparison is reported under that name. Empty: the scene file itself.
  std::filesystem::path source;
  double time_limit_seconds = 120.0;
  // lighting::Variation bits for the engine: to explore how a reference quirk explains a
  // difference (`fixedlight compare --variation NAME`); never set by the conformance runner.
  uint32_t variations = 0;
  // lighting::PeerDeviation bits: the engine makes another implementation's mistake, to prove
  // the corpus catches it (the deviation-detection test). Never set by the CLI or the runner.
  uint32_t deviations = 0;
  // Keep both backends' frames in the comparison, for write_comparison_report.
  bool keep_images = false;
  // Split the worst vertices' colours into their terms and say which explains the difference.
  bool attribute = true;
  // A difference in a scene that is not listed for a known defect: try each registered
  // variation for the driver, and name the defect whose variation makes the engine match.
  bool recognise_defects = true;
  // Run the reference through this serving child (of the same driver) instead of a child per
  // scene: for callers that compare many scenes on one thread (random, stress).
  ReferenceServer* reference_server = nullptr;
};

enum class Verdict { Pass, Fail, KnownDefect, Error };
struct SceneComparison;
// A place in the scene as the user can find it: "file:line:column" for a scene file; for a scene
// made from a program or trace (a temporary file, gone after the run) "prog.c, line 12 of its
// scene" (the scene is kept as scene.scn in a report folder, and `fixedlight record` or
// `import` writes it).
std::string shown_location(const SceneComparison& c, const scenes::SourceLocation& where);
std::string_view verdict_name(Verdict v);

struct SceneComparison {
  std::string scene;                // the path as given (the program or trace a scene was made from)
  std::string scene_name;           // file name
  std::string scene_file;           // the scene file replayed (made from `scene` for a program or trace)
  // The comparison's name in a run's report folder, unique within the run (set by the runner);
  // empty: the file name without ".scn".
  std::string report_name;
  int width = 0, height = 0;
  std::size_t calls = 0, frames = 0;
  Driver driver = Driver::Llvmpipe;
  ReferenceRun::Status reference_status = ReferenceRun::Status::Failed;
  ReferenceEnvironment reference_env;  // what the reference child ran under
  std::string renderer, version;
  double reference_seconds = 0.0, engine_seconds = 0.0;
  VertexDiff float_diff, spec_diff;
  // Against llvmpipe: the float mode with llvmpipe's program arithmetic (the one the pixels use).
  VertexDiff llvmpipe_diff;
  // The plain float mode's feedback differed from llvmpipe's and the llvmpipe flavour matched:
  // judged by it. In structure (a triangle culled or not on the last bit of its window
  // coordinates), or in colours where llvmpipe's pow approximation is amplified beyond the float
  // mode's tolerance (a normal longer than 1 under a high shininess: (n.h)^s of n.h > 1).
  bool structure_from_llvmpipe_program = false;
  bool colours_from_llvmpipe_program = false;
  bool sums_from_llvmpipe_program = false;  // the same for the colour sums
  ColorSumDiff float_sums, spec_sums;  // measured only for scenes with a separate specular colour
  std::vector<PixelDiff> pixels;       // per frame: the engine's float-mode rasterizer vs the reference
  std::size_t engine_frames = 0, reference_frames = 0;
  std::size_t calls_with_errors = 0;         // in the reference
  std::vector<ErrorMismatch> error_mismatches;
  // Frames that drew with state fixedlight does not model (scenes::FrameComparability): their
  // pixels are not compared ("uses GL_TEXTURE_2D"), nor their vertices when `vertices` says so.
  struct NotComparable {
    int frame = 0;
    std::string uses;      // "GL_TEXTURE_2D, GL_FOG"
    bool vertices = false;
  };
  std::vector<NotComparable> not_comparable;
  std::size_t unmodelled_calls = 0;          // calls the engine ignores (their GL errors are not compared)
  std::vector<scenes::SceneNote> notes;      // the scene's notes: what was accepted and ignored
  const KnownDefect* defect = nullptr;       // when the scene is listed as showing one, or shows one
  // The defect was recognised by its behaviour (its variation makes the engine match), not
  // because the scene is listed for it.
  bool defect_by_behaviour = false;
  // ... and by its signature: a registered condition of the vertices (lighting::SpecCondition)
  // that explains every spec-mode vertex outside tolerance, where the float mode matches.
  bool defect_by_signature = false;
  // A second defect recognised with the first: only the two variations together explain the
  // difference (recognised by behaviour), or (second_by_signature) the first's variation leaves
  // exactly the second's signature, a defect without a variation.
  const KnownDefect* second_defect = nullptr;
  bool second_by_signature = false;
  // A third, where only three variations together explain it (the closest pair and one more),
  // or (third_by_signature) a pair's variations leave exactly the third's signature.
  const KnownDefect* third_defect = nullptr;
  bool third_by_signature = false;
  const KnownDefect* fourth_defect = nullptr;  // the closest triple and one more

  // The conditions found on the spec mode's vertices outside tolerance (lighting::SpecCondition
  // bits), and whether every one of them has one.
  uint32_t spec_conditions = 0;
  bool spec_conditions_cover = false;
  std::vector<Attribution> attributions;     // the float mode's worst vertices, split into terms
  // The GL lighting state the scene's draws ran with (with CompareOptions::attribute): each
  // distinct lighting key and how many draws used it, and the full state of the last lit draw.
  std::vector<std::pair<std::string, std::size_t>> lighting_keys;
  std::vector<std::string> last_lighting_state;
  Verdict verdict = Verdict::Error;
  std::string reason;                        // one line: why this verdict
  // With CompareOptions::keep_images: the frames the pixel diff compared (the engine's are those
  // of its llvmpipe-program run against llvmpipe, of the plain float run against softpipe).
  std::vector<raster::Framebuffer> engine_images;
  std::vector<Frame> reference_images;
};

// The folder of one comparison's pictures inside a report: "<scene stem>.<driver>".
std::string report_folder_name(const SceneComparison& c);

// The figures of one comparison that the summary table, the JSON and the HTML report show.
struct ComparisonFigures {
  std::size_t vertices = 0;          // compared (float mode)
  double max_vertex_error = 0.0;     // largest colour difference of any channel (float mode)
  double max_vertex_ulps = 0.0;
  uint64_t pixels = 0, identical_pixels = 0;  // over every compared frame (comparable ones)
  int max_lsb = 0;                   // largest channel difference of any pixel
  bool pixels_compared() const { return pixels != 0; }
  double identical_share() const { return pixels ? double(identical_pixels) / double(pixels) : 1.0; }
};
ComparisonFigures figures(const SceneComparison& c);

SceneComparison compare_scene(const std::filesystem::path& scene_file, const CompareOptions& options);
// The same against a reference run already made (`ref` from run_reference with options.driver),
// so that one reference run can serve several engine configurations.
SceneComparison compare_with_reference(const std::filesystem::path& scene_file, const scenes::Scene& scene,
                                       const ReferenceRun& ref, const CompareOptions& options);

void print_comparison(std::ostream& os, const SceneComparison& c);
// "2 of 5 frames not comparable (frame 1: uses GL_TEXTURE_2D; frame 3: uses GL_FOG)", or "".
std::string not_comparable_summary(const SceneComparison& c);
// The status tables show: the verdict's name, with "(2/5 frames not comparable)" when some were not.
std::string status_text(const SceneComparison& c);
nlohmann::json comparison_json(const SceneComparison& c);

// Writes into `dir` (created if missing) comparison.txt and comparison.json, and per frame K
// frame-K-reference.png and frame-K-engine.png (RGBA8, top row first), and, where the pixels
// were compared, frame-K-heatmap.png (difference_heatmap) and frame-K-difference.exr
// (signed_difference). Returns the files written; throws std::runtime_error naming a file that
// could not be written (each file is written whole or not at all).
std::vector<std::filesystem::path> write_comparison_report(const std::filesystem::path& dir, const SceneComparison& c);

}  // namespace fl::conformance
