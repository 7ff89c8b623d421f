// `fixedlight bench`: run time against error, every mode side by side in one run. For each scene
// the engine's spec (double), float (the generic path) and fast (the specialised SIMD kernel over
// threads) modes and OSMesa under llvmpipe and softpipe: the time per frame over N repeats
// (median, min, max), lit vertices and window pixels per second, and the error of its vertex
// colours and pixels against the spec mode, the double-precision truth.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fl::conformance {

enum class BenchMode { Spec, Float, Fast, OsmesaLlvmpipe, OsmesaSoftpipe };
std::string_view bench_mode_name(BenchMode m);

struct BenchOptions {
  int repeats = 5;
  std::vector<BenchMode> modes{BenchMode::Spec, BenchMode::Float, BenchMode::Fast, BenchMode::OsmesaLlvmpipe,
                               BenchMode::OsmesaSoftpipe};
  double time_limit_seconds = 600.0;  // per reference run
  bool errors = true;                 // measure the errors against the spec mode (an extra run each)
};

struct ModeResult {
  BenchMode mode = BenchMode::Spec;
  bool ok = false;
  std::string message;                // why not, when !ok
  std::vector<double> frame_seconds;  // every frame of every repeat
  double median = 0.0, min = 0.0, max = 0.0;  // seconds per frame
  double lit_vertices_per_second = 0.0, pixels_per_second = 0.0;
  // Against the spec mode (feedback colours, unclamped; pixels, RGBA8):
  bool vertex_error_measured = false;
  uint64_t vertices_compared = 0;
  double vertex_max_abs = 0.0, vertex_mean_abs = 0.0, vertex_max_ulps = 0.0;
  bool pixel_error_measured = false;
  int pixel_max_lsb = 0;
  double pixel_mean_lsb = 0.0;        // per channel, over every pixel of every frame
};

struct SceneBench {
  std::string scene;                  // the path
  std::string name;                   // file stem
  int width = 0, height = 0;
  std::size_t frames = 0;
  uint64_t lit_vertices_per_frame = 0;  // as the engine counts them (vertices the lighting stage processed)
  std::vector<ModeResult> modes;
};

// The built-in benchmark scenes, written as scene files into `dir` (created): 1M vertices with 1
// and with 8 lights (directional, positional, spot, local viewer), the 8-light one fully culled,
// 1M vertices under 8 directional lights and an infinite viewer, a 512x512 frame of 500k
// depth-tested triangles fed as GLUT spheres, a fill-bound 2048x2048 frame of large triangles,
// and the lecture's material.c (from the corpus).
std::vector<std::filesystem::path> write_builtin_bench_scenes(const std::filesystem::path& dir,
                                                              const std::filesystem::path& corpus_dir);

// Runs one scene in every mode; `progress` gets a line per step.
SceneBench bench_scene(const std::filesystem::path& scene, const BenchOptions& options,
                       const std::function<void(const std::string&)>& progress = {});

void print_bench(std::ostream& os, const std::vector<SceneBench>& results);
nlohmann::json bench_json(const std::vector<SceneBench>& results);
// An SVG plot of time per frame against the largest vertex colour error, one point per mode and
// scene (log scales; exact results on the bottom line).
std::string bench_svg(const std::vector<SceneBench>& results);

}  // namespace fl::conformance
