// `fixedlight bench` (bench.h).
#include "fixedlight/conformance/bench.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <ostream>

#include "fixedlight/conformance/engine_backend.h"
#include "fixedlight/conformance/image_io.h"
#include "fixedlight/conformance/reference.h"
#include "fixedlight/conformance/vertex_diff.h"
#include "fixedlight/scenes/parser.h"

namespace fl::conformance {

std::string_view bench_mode_name(BenchMode m) {
  switch (m) {
    case BenchMode::Spec: return "spec";
    case BenchMode::Float: return "float";
    case BenchMode::Fast: return "fast";
    case BenchMode::OsmesaLlvmpipe: return "osmesa-llvmpipe";
    case BenchMode::OsmesaSoftpipe: return "osmesa-softpipe";
  }
  return "?";
}

namespace {

// ---- the built-in scenes ------------------------------------------------------------------

constexpr const char* kHeader =
    "/* A built-in benchmark scene of fixedlight bench (conformance/src/bench.cpp). */\n";

// Eight lights of every kind: three directional, three positional (two attenuated), two spots.
std::string eight_lights() {
  return R"(GLfloat p0[] = { 1.0, 1.0, 1.0, 0.0 };
GLfloat p1[] = { -1.0, 0.5, 1.0, 0.0 };
GLfloat p2[] = { 0.0, -1.0, 0.5, 0.0 };
GLfloat p3[] = { 0.0, 0.0, 2.0, 1.0 };
GLfloat p4[] = { 1.0, 1.0, 1.5, 1.0 };
GLfloat p5[] = { -1.0, -1.0, 1.0, 1.0 };
GLfloat p6[] = { 0.0, 0.0, 3.0, 1.0 };
GLfloat p7[] = { 1.0, 0.0, 2.0, 1.0 };
GLfloat down[] = { 0.0, 0.0, -1.0 };
GLfloat slant[] = { -0.5, 0.0, -1.0 };
GLfloat dim[] = { 0.15, 0.12, 0.1, 1.0 };
GLfloat spec[] = { 0.3, 0.3, 0.3, 1.0 };
glLightfv(GL_LIGHT0, GL_POSITION, p0);
glLightfv(GL_LIGHT1, GL_POSITION, p1);
glLightfv(GL_LIGHT2, GL_POSITION, p2);
glLightfv(GL_LIGHT3, GL_POSITION, p3);
glLightfv(GL_LIGHT4, GL_POSITION, p4);
glLightf(GL_LIGHT4, GL_LINEAR_ATTENUATION, 0.2);
glLightfv(GL_LIGHT5, GL_POSITION, p5);
glLightf(GL_LIGHT5, GL_QUADRATIC_ATTENUATION, 0.1);
glLightfv(GL_LIGHT6, GL_POSITION, p6);
glLightfv(GL_LIGHT6, GL_SPOT_DIRECTION, down);
glLightf(GL_LIGHT6, GL_SPOT_CUTOFF, 30.0);
glLightf(GL_LIGHT6, GL_SPOT_EXPONENT, 10.0);
glLightfv(GL_LIGHT7, GL_POSITION, p7);
glLightfv(GL_LIGHT7, GL_SPOT_DIRECTION, slant);
glLightf(GL_LIGHT7, GL_SPOT_CUTOFF, 45.0);
glLightf(GL_LIGHT7, GL_SPOT_EXPONENT, 4.0);
glLightf(GL_LIGHT7, GL_LINEAR_ATTENUATION, 0.1);
)" + std::string([] {
           std::string s;
           for (int i = 0; i < 8; ++i)
             s += fmt::format("glLightfv(GL_LIGHT{0}, GL_DIFFUSE, dim);\nglLightfv(GL_LIGHT{0}, GL_SPECULAR, spec);\n"
                              "glEnable(GL_LIGHT{0});\n", i);
           return s;
         }());
}

std::string eight_directional_lights() {
  std::string s;
  for (int i = 0; i < 8; ++i) {
    const double a = i * 0.785398, e = 0.3 + 0.08 * i;
    s += fmt::format("GLfloat d{0}[] = {{ {1:.5f}, {2:.5f}, {3:.5f}, 0.0 }};\n", i, std::cos(a) * std::cos(e),
                     std::sin(a) * std::cos(e), std::sin(e) + 0.5);
  }
  s += "GLfloat dim[] = { 0.15, 0.12, 0.1, 1.0 };\nGLfloat spec[] = { 0.3, 0.3, 0.3, 1.0 };\n";
  for (int i = 0; i < 8; ++i)
    s += fmt::format("glLightfv(GL_LIGHT{0}, GL_POSITION, d{0});\nglLightfv(GL_LIGHT{0}, GL_DIFFUSE, dim);\n"
                     "glLightfv(GL_LIGHT{0}, GL_SPECULAR, spec);\nglEnable(GL_LIGHT{0});\n", i);
  return s;
}

constexpr const char* kMaterial = R"(GLfloat mat_specular[] = { 0.8, 0.8, 0.8, 1.0 };
GLfloat mat_diffuse[] = { 0.7, 0.6, 0.5, 1.0 };
glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, mat_specular);
glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, mat_diffuse);
glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 32.0);
)";

// 1,002,000 vertices as 334,000 independent triangles (each vertex lit once, in one
// glDrawArrays), covering a 512x512 window, with the normals of a bumpy surface.
std::string million_vertices(const std::string& lights, bool local_viewer, bool culled) {
  constexpr int kCols = 1000, kRows = 167;
  std::string s = kHeader;
  s += "glutInitWindowSize(512, 512);\nglutInitDisplayMode(GLUT_RGBA | GLUT_SINGLE | GLUT_DEPTH);\n";
  s += "static const GLfloat grid[] = {\n";
  auto vertex = [&](double x, double y) {
    const double z = 0.1 * std::sin(6.0 * x) * std::cos(5.0 * y);
    double nx = -0.6 * std::cos(6.0 * x) * std::cos(5.0 * y), ny = 0.5 * std::sin(6.0 * x) * std::sin(5.0 * y), nz = 1.0;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    nx /= len, ny /= len, nz /= len;
    s += fmt::format("{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},\n", x, y, z, nx, ny, nz);
  };
  for (int r = 0; r < kRows; ++r) {
    const double y0 = -1.0 + 2.0 * r / kRows, y1 = -1.0 + 2.0 * (r + 1) / kRows;
    for (int c = 0; c < kCols; ++c) {
      const double x0 = -1.0 + 2.0 * c / kCols, x1 = -1.0 + 2.0 * (c + 1) / kCols;
      vertex(x0, y0), vertex(x1, y0), vertex(x1, y1);
      vertex(x0, y0), vertex(x1, y1), vertex(x0, y1);
    }
  }
  s += "};\n";
  s += "glClearColor(0.0, 0.0, 0.0, 0.0);\nglEnable(GL_DEPTH_TEST);\nglMatrixMode(GL_PROJECTION);\n"
       "glOrtho(-1.0, 1.0, -1.0, 1.0, -5.0, 5.0);\nglMatrixMode(GL_MODELVIEW);\n";
  s += lights;
  s += kMaterial;
  if (local_viewer) s += "glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);\n";
  if (culled) s += "glEnable(GL_CULL_FACE);\nglCullFace(GL_FRONT_AND_BACK);\n";
  s += "glEnable(GL_LIGHTING);\nglEnableClientState(GL_VERTEX_ARRAY);\nglEnableClientState(GL_NORMAL_ARRAY);\n"
       "glVertexPointer(3, GL_FLOAT, 24, grid);\nglNormalPointer(GL_FLOAT, 24, grid + 3);\n"
       "glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);\n";
  s += fmt::format("glDrawArrays(GL_TRIANGLES, 0, {});\nglutSwapBuffers();\n", kCols * kRows * 6);
  return s;
}

// About 500k depth-tested triangles as 122 overlapping GLUT spheres (freeglut's client arrays and
// glDrawElements) in a 512x512 window, 8 lights.
std::string spheres_500k() {
  std::string s = kHeader;
  s += "glutInitWindowSize(512, 512);\nglutInitDisplayMode(GLUT_RGBA | GLUT_SINGLE | GLUT_DEPTH);\n";
  s += "glClearColor(0.0, 0.0, 0.0, 0.0);\nglEnable(GL_DEPTH_TEST);\nglMatrixMode(GL_PROJECTION);\n"
       "glOrtho(-1.0, 1.0, -1.0, 1.0, -5.0, 5.0);\nglMatrixMode(GL_MODELVIEW);\n";
  s += eight_lights();
  s += kMaterial;
  s += "glEnable(GL_LIGHTING);\nglClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);\n";
  int n = 0;
  for (int r = 0; r < 11 && n < 122; ++r)
    for (int c = 0; c < 12 && n < 122; ++c, ++n)
      s += fmt::format("glPushMatrix();\nglTranslatef({:.4f}, {:.4f}, {:.4f});\nglutSolidSphere(0.14, 64, 32);\nglPopMatrix();\n",
                       -0.9 + 0.165 * c, -0.9 + 0.18 * r, 0.01 * ((r * 7 + c * 3) % 11));
  s += "glutSwapBuffers();\n";
  return s;
}

// Fill-bound: 16 window-filling quads (32 triangles) at increasing depth in a 2048x2048 window,
// each drawn over the last, with 2 lights and smooth colour.
std::string fill_2048() {
  std::string s = kHeader;
  s += "glutInitWindowSize(2048, 2048);\nglutInitDisplayMode(GLUT_RGBA | GLUT_SINGLE | GLUT_DEPTH);\n";
  s += "GLfloat p0[] = { 0.3, 0.4, 1.0, 0.0 };\nGLfloat p1[] = { -0.5, 0.2, 1.0, 1.0 };\n"
       "glClearColor(0.0, 0.0, 0.0, 0.0);\nglEnable(GL_DEPTH_TEST);\nglDepthFunc(GL_LEQUAL);\n"
       "glMatrixMode(GL_PROJECTION);\nglOrtho(-1.0, 1.0, -1.0, 1.0, -5.0, 5.0);\nglMatrixMode(GL_MODELVIEW);\n"
       "glLightfv(GL_LIGHT0, GL_POSITION, p0);\nglLightfv(GL_LIGHT1, GL_POSITION, p1);\n"
       "glLightf(GL_LIGHT1, GL_LINEAR_ATTENUATION, 0.3);\nglEnable(GL_LIGHT0);\nglEnable(GL_LIGHT1);\n";
  s += kMaterial;
  s += "glEnable(GL_LIGHTING);\nglClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);\n";
  for (int q = 0; q < 16; ++q) {
    const double z = 1.0 - 0.1 * q;
    s += "glBegin(GL_QUADS);\n";
    s += fmt::format("glNormal3f(-0.3, -0.3, 0.9); glVertex3f(-1.0, -1.0, {0:.2f});\n"
                     "glNormal3f(0.3, -0.3, 0.9); glVertex3f(1.0, -1.0, {0:.2f});\n"
                     "glNormal3f(0.3, 0.3, 0.9); glVertex3f(1.0, 1.0, {0:.2f});\n"
                     "glNormal3f(-0.3, 0.3, 0.9); glVertex3f(-1.0, 1.0, {0:.2f});\n", z);
    s += "glEnd();\n";
  }
  s += "glutSwapBuffers();\n";
  return s;
}

// ---- measuring ----------------------------------------------------------------------------

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void set_times(ModeResult& r, const std::vector<double>& seconds) {
  r.frame_seconds = seconds;
  r.median = median_of(seconds);
  r.min = seconds.empty() ? 0.0 : *std::min_element(seconds.begin(), seconds.end());
  r.max = seconds.empty() ? 0.0 : *std::max_element(seconds.begin(), seconds.end());
}

void set_rates(ModeResult& r, uint64_t lit_per_frame, uint64_t pixels_per_frame) {
  if (!r.ok || r.median <= 0.0) return;
  r.lit_vertices_per_second = double(lit_per_frame) / r.median;
  r.pixels_per_second = double(pixels_per_frame) / r.median;
}

void set_vertex_error(ModeResult& r, const VertexDiff& d) {
  if (!d.structure_ok) {
    r.message = "feedback structure differs from the spec mode's: " + d.structure_message;
    return;
  }
  r.vertex_error_measured = true;
  r.vertices_compared = d.vertices;
  double sum = 0.0;
  for (int q : {kR, kG, kB, kA}) {
    r.vertex_max_abs = std::max(r.vertex_max_abs, d.stats[q].max_abs);
    r.vertex_max_ulps = std::max(r.vertex_max_ulps, d.stats[q].max_ulps);
    sum += d.stats[q].mean_abs();
  }
  r.vertex_mean_abs = sum / 4.0;
}

void set_pixel_error(ModeResult& r, const std::vector<Rgba8Image>& truth, const std::vector<Rgba8Image>& frames) {
  if (truth.size() != frames.size()) return;
  uint64_t channels = 0;
  double sum = 0.0;
  for (std::size_t f = 0; f < truth.size(); ++f) {
    if (truth[f].rgba.size() != frames[f].rgba.size()) return;
    for (std::size_t i = 0; i < truth[f].rgba.size(); ++i) {
      const int d = std::abs(int(truth[f].rgba[i]) - int(frames[f].rgba[i]));
      r.pixel_max_lsb = std::max(r.pixel_max_lsb, d);
      sum += d;
      ++channels;
    }
  }
  r.pixel_error_measured = true;
  r.pixel_mean_lsb = channels ? sum / double(channels) : 0.0;
}

template <class Frames>
std::vector<Rgba8Image> images_of(const Frames& frames) {
  std::vector<Rgba8Image> out;
  for (const auto& f : frames) out.push_back(to_rgba8_image(f));
  return out;
}

}  // namespace

std::vector<std::filesystem::path> write_builtin_bench_scenes(const std::filesystem::path& dir,
                                                              const std::filesystem::path& corpus_dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> out;
  auto put = [&](const std::string& name, const std::string& text) {
    const auto file = dir / (name + ".scn");
    write_file_atomically(file, text);
    out.push_back(file);
  };
  const std::string one_light =
      "GLfloat p0[] = { 1.0, 1.0, 1.0, 0.0 };\nglLightfv(GL_LIGHT0, GL_POSITION, p0);\nglEnable(GL_LIGHT0);\n";
  put("vertices_1m_1light", million_vertices(one_light, false, false));
  put("vertices_1m_8lights", million_vertices(eight_lights(), true, false));
  put("vertices_1m_8lights_culled", million_vertices(eight_lights(), true, true));
  put("vertices_1m_8directional", million_vertices(eight_directional_lights(), false, false));
  put("triangles_500k_512", spheres_500k());
  put("fill_2048", fill_2048());
  const auto material = corpus_dir / "lecture_material.scn";
  if (std::filesystem::exists(material)) out.push_back(material);
  return out;
}

SceneBench bench_scene(const std::filesystem::path& file, const BenchOptions& options,
                       const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  SceneBench b;
  b.scene = file.string();
  b.name = file.stem().string();
  const scenes::Scene scene = scenes::load_scene(file);  // throws scenes::ParseError
  b.width = scene.window_width;
  b.height = scene.window_height;
  b.frames = scene.frame_ends.size();
  const uint64_t pixels_per_frame = uint64_t(b.width) * uint64_t(b.height);

  // The truth, when the errors are measured: the spec mode's feedback and frames.
  EngineRun<Arithmetic::Spec> truth;
  if (options.errors) truth = run_engine<Arithmetic::Spec>(scene, EngineOptions{});
  const std::vector<Rgba8Image> truth_images = images_of(truth.frames);
  // Lit vertices per frame, as the engine counts them: from any engine run of this scene.
  std::optional<uint64_t> lit_total;
  if (options.errors) lit_total = truth.lit_vertices;

  for (BenchMode mode : options.modes) {
    ModeResult r;
    r.mode = mode;
    say(fmt::format("{}: {}", b.name, bench_mode_name(mode)));
    if (mode == BenchMode::OsmesaLlvmpipe || mode == BenchMode::OsmesaSoftpipe) {
      ReferenceOptions ro;
      ro.driver = mode == BenchMode::OsmesaLlvmpipe ? Driver::Llvmpipe : Driver::Softpipe;
      ro.time_limit_seconds = options.time_limit_seconds;
      ro.bench_repeats = options.repeats;
      ro.frames = true;
      const ReferenceRun timed = run_reference(file, ro);
      if (timed.status != ReferenceRun::Status::Ok) {
        r.message = fmt::format("reference {}: {}", status_name(timed.status), timed.message);
        b.modes.push_back(r);
        continue;
      }
      r.ok = true;
      set_times(r, timed.frame_seconds);
      if (options.errors) {
        set_pixel_error(r, truth_images, images_of(timed.frames));
        ReferenceOptions fo;
        fo.driver = ro.driver;
        fo.time_limit_seconds = options.time_limit_seconds;
        fo.frames = false;
        const ReferenceRun fb = run_reference(file, fo);
        if (fb.status == ReferenceRun::Status::Ok)
          set_vertex_error(r, diff_vertices(Arithmetic::Spec, ro.driver, truth.feedback, fb.feedback));
      }
    } else {
      EngineOptions eo;
      eo.llvmpipe_program = mode != BenchMode::Spec;  // the flavour whose pixels match llvmpipe
      eo.fast_lighting = mode == BenchMode::Fast;
      eo.feedback = false;
      eo.keep_frames = false;
      eo.float_colors = false;  // timed for RGBA8 pictures, as OSMesa renders them
      eo.errors = false;
      std::vector<double> seconds;
      const auto timed = [&](const auto& run) {
        seconds.insert(seconds.end(), run.frame_seconds.begin(), run.frame_seconds.end());
        lit_total = run.lit_vertices;
      };
      for (int k = 0; k < options.repeats; ++k) {
        if (mode == BenchMode::Spec) timed(run_engine<Arithmetic::Spec>(scene, eo));
        else timed(run_engine<Arithmetic::Float>(scene, eo));
      }
      r.ok = true;
      set_times(r, seconds);
      if (options.errors) {
        if (mode == BenchMode::Spec) {
          r.vertex_error_measured = r.pixel_error_measured = true;  // the truth itself: exact
          r.vertices_compared = 0;
        } else {
          EngineOptions measured;
          measured.llvmpipe_program = true;
          measured.fast_lighting = mode == BenchMode::Fast;
          const auto run = run_engine<Arithmetic::Float>(scene, measured);
          set_vertex_error(r, diff_vertices(Arithmetic::Spec, Driver::Llvmpipe, truth.feedback, run.feedback));
          set_pixel_error(r, truth_images, images_of(run.frames));
        }
      }
    }
    b.modes.push_back(r);
  }
  if (!lit_total) {  // only OSMesa modes ran: count with the cheapest engine run (no pixels, no feedback)
    EngineOptions count;
    count.rasterize = count.feedback = count.errors = false;
    count.fast_lighting = true;
    lit_total = run_engine<Arithmetic::Float>(scene, count).lit_vertices;
  }
  b.lit_vertices_per_frame = b.frames ? *lit_total / b.frames : *lit_total;
  for (ModeResult& r : b.modes) set_rates(r, b.lit_vertices_per_frame, pixels_per_frame);
  return b;
}

void print_bench(std::ostream& os, const std::vector<SceneBench>& results) {
  for (const SceneBench& b : results) {
    os << fmt::format("{} ({}x{}, {} frame{}, {} lit vertices per frame)\n", b.name, b.width, b.height, b.frames,
                      b.frames == 1 ? "" : "s", b.lit_vertices_per_frame);
    os << fmt::format("  {:<16} {:>10} {:>10} {:>10} {:>8} {:>11} {:>11} {:>10} {:>10} {:>8} {:>8}\n", "mode",
                      "median ms", "min ms", "max ms", "ratio", "Mvert/s", "Mpixel/s", "vtx max", "vtx mean",
                      "px max", "px mean");
    const ModeResult* baseline = nullptr;
    for (const ModeResult& r : b.modes)
      if (r.ok && r.mode == BenchMode::OsmesaLlvmpipe) baseline = &r;
    for (const ModeResult& r : b.modes) {
      if (!r.ok) {
        os << fmt::format("  {:<16} {}\n", bench_mode_name(r.mode), r.message);
        continue;
      }
      const std::string ratio = baseline && r.median > 0 ? fmt::format("{:.2f}x", baseline->median / r.median) : "-";
      // (Nothing to compare when every primitive was culled: no feedback vertices.)
      const bool vertices = r.vertex_error_measured && (r.mode == BenchMode::Spec || r.vertices_compared > 0);
      const std::string vmax = vertices ? fmt::format("{:.2e}", r.vertex_max_abs) : "-";
      const std::string vmean = vertices ? fmt::format("{:.2e}", r.vertex_mean_abs) : "-";
      const std::string pmax = r.pixel_error_measured ? fmt::format("{}", r.pixel_max_lsb) : "-";
      const std::string pmean = r.pixel_error_measured ? fmt::format("{:.4f}", r.pixel_mean_lsb) : "-";
      os << fmt::format("  {:<16} {:>10.2f} {:>10.2f} {:>10.2f} {:>8} {:>11.2f} {:>11.2f} {:>10} {:>10} {:>8} {:>8}\n",
                        bench_mode_name(r.mode), 1e3 * r.median, 1e3 * r.min, 1e3 * r.max, ratio,
                        r.lit_vertices_per_second / 1e6, r.pixels_per_second / 1e6, vmax, vmean, pmax, pmean);
    }
  }
  os << "ratio: OSMesa llvmpipe's median time over the mode's (above 1: faster than llvmpipe). Errors against the\n"
        "spec mode: vertex colours (feedback, unclamped, max and mean absolute) and pixels (RGBA8, LSB).\n";
}

nlohmann::json bench_json(const std::vector<SceneBench>& results) {
  nlohmann::json j = nlohmann::json::array();
  for (const SceneBench& b : results) {
    nlohmann::json s{{"scene", b.scene},       {"name", b.name},     {"width", b.width},
                     {"height", b.height},     {"frames", b.frames}, {"lit_vertices_per_frame", b.lit_vertices_per_frame},
                     {"modes", nlohmann::json::array()}};
    for (const ModeResult& r : b.modes) {
      nlohmann::json m{{"mode", bench_mode_name(r.mode)}, {"ok", r.ok}, {"message", r.message}};
      if (r.ok) {
        m["frame_seconds"] = r.frame_seconds;
        m["median_seconds"] = r.median;
        m["min_seconds"] = r.min;
        m["max_seconds"] = r.max;
        m["lit_vertices_per_second"] = r.lit_vertices_per_second;
        m["pixels_per_second"] = r.pixels_per_second;
        if (r.vertex_error_measured)
          m["vertex_error"] = {{"vertices", r.vertices_compared}, {"max_abs", r.vertex_max_abs},
                               {"mean_abs", r.vertex_mean_abs}, {"max_ulps", r.vertex_max_ulps}};
        if (r.pixel_error_measured) m["pixel_error"] = {{"max_lsb", r.pixel_max_lsb}, {"mean_lsb", r.pixel_mean_lsb}};
      }
      s["modes"].push_back(m);
    }
    j.push_back(s);
  }
  return j;
}

std::string bench_svg(const std::vector<SceneBench>& results) {
  constexpr double W = 900, H = 560, left = 80, right = 220, top = 40, bottom = 60;
  const double pw = W - left - right, ph = H - top - bottom;
  double tmin = 1e30, tmax = 0, emin = 1e30, emax = 0;
  for (const SceneBench& b : results)
    for (const ModeResult& r : b.modes) {
      if (!r.ok || r.median <= 0) continue;
      tmin = std::min(tmin, r.median), tmax = std::max(tmax, r.median);
      if (r.vertex_error_measured && r.vertex_max_abs > 0) emin = std::min(emin, r.vertex_max_abs), emax = std::max(emax, r.vertex_max_abs);
    }
  if (tmax <= 0) tmin = 1e-3, tmax = 1.0;
  if (emax <= 0) emin = 1e-8, emax = 1e-2;
  const double lt0 = std::floor(std::log10(tmin)), lt1 = std::ceil(std::log10(tmax)) + (tmin == tmax ? 1 : 0);
  const double le0 = std::floor(std::log10(emin)) - 1, le1 = std::ceil(std::log10(emax)) + (emin == emax ? 1 : 0);
  auto X = [&](double t) { return left + pw * (std::log10(t) - lt0) / (lt1 - lt0); };
  auto Y = [&](double e) {
    const double le = e > 0 ? std::log10(e) : le0;  // exact results sit on the bottom line
    return top + ph * (1.0 - (le - le0) / (le1 - le0));
  };
  static constexpr const char* kColours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e"};
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{}\" y=\"22\" font-size=\"15\">fixedlight bench: time per frame against the largest vertex colour error</text>\n",
      W, H, left);
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n", left, top, pw, ph);
  for (double e = lt0; e <= lt1 + 1e-9; e += 1)
    s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\"/><text x=\"{0}\" y=\"{3}\" "
                     "text-anchor=\"middle\">{4}</text>\n",
                     X(std::pow(10.0, e)), top, top + ph, top + ph + 18, e >= 0 ? fmt::format("{:g} s", std::pow(10.0, e))
                                                                             : fmt::format("{:g} ms", 1e3 * std::pow(10.0, e)));
  for (double e = le0; e <= le1 + 1e-9; e += 1)
    s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#ddd\"/><text x=\"{3}\" y=\"{4}\" "
                     "text-anchor=\"end\">{5}</text>\n",
                     left, Y(std::pow(10.0, e)), left + pw, left - 6, Y(std::pow(10.0, e)) + 4,
                     e == le0 ? std::string("exact") : fmt::format("1e{:g}", e));
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">median time per frame (log)</text>\n", left + pw / 2, H - 15);
  s += fmt::format("<text transform=\"translate(18,{}) rotate(-90)\" text-anchor=\"middle\">max |colour - spec| over "
                   "vertices (log)</text>\n",
                   top + ph / 2);
  auto marker = [&](int shape, double x, double y, const char* colour) {
    const std::string style = fmt::format("fill=\"{}\" fill-opacity=\"0.85\" stroke=\"#222\" stroke-width=\"0.6\"", colour);
    switch (shape % 4) {
      case 0: return fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" {}/>", x, y, style);
      case 1: return fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"9\" height=\"9\" {}/>", x - 4.5, y - 4.5, style);
      case 2: return fmt::format("<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" {}/>", x, y - 6, x + 6, y,
                                 x, y + 6, x - 6, y, style);
      default: return fmt::format("<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" {}/>", x, y - 6, x + 6, y + 5, x - 6,
                                  y + 5, style);
    }
  };
  for (std::size_t si = 0; si < results.size(); ++si)
    for (const ModeResult& r : results[si].modes) {
      if (!r.ok || r.median <= 0 || !r.vertex_error_measured) continue;
      if (r.mode != BenchMode::Spec && r.vertices_compared == 0) continue;  // nothing drawn (culled)
      s += marker(int(si), X(r.median), Y(r.vertex_max_abs), kColours[int(r.mode)]) +
           fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{}</text>\n", X(r.median) + 7,
                       Y(r.vertex_max_abs) - 5, si + 1);
    }
  double ly = top + 10;
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\">mode (colour)</text>\n", left + pw + 15, ly);
  for (int m = 0; m < 5; ++m) {
    ly += 18;
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"10\" height=\"10\" fill=\"{}\"/><text x=\"{}\" y=\"{}\">{}</text>\n",
                     left + pw + 15, ly - 9, kColours[m], left + pw + 32, ly, bench_mode_name(BenchMode(m)));
  }
  ly += 28;
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\">scene (shape)</text>\n", left + pw + 15, ly);
  for (std::size_t si = 0; si < results.size(); ++si) {
    ly += 18;
    s += marker(int(si), left + pw + 20, ly - 4, "#bbb") +
         fmt::format("<text x=\"{}\" y=\"{}\">{} {}</text>\n", left + pw + 32, ly, si + 1, results[si].name);
  }
  s += "</svg>\n";
  return s;
}

}  // namespace fl::conformance
