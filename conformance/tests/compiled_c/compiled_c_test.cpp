// The promise, tested: `fixedlight render SCENE --backend osmesa` gives exactly the pixels that
// the same scene gives when compiled as C against OSMesa.
//
// Two Catch2 tests per scene file (registered from the generated table, so CTest sees each one):
//  * "compiled C: <scene>": the scene compiled as C (the body of a generated function), run in
//    this process in an OSMesa context made as the reference makes it, against
//    fl::conformance::run_reference: every frame, every RGBA byte and every depth value.
//  * "render PNG: <scene>": `fixedlight render SCENE --backend osmesa -o X.png --frame K` for
//    every frame K, read back with libpng, against the reference's frame K.
#include <algorithm>
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiled_scene.h"
#include "fixedlight/conformance/image_io.h"
#include "fixedlight/conformance/reference.h"
#include "fixedlight/scenes/parser.h"

extern char** environ;

// CHECK / REQUIRE with a message that says what differs (Catch2 2.x has no *_MESSAGE macros).
#define FL_CHECK(cond, msg) \
  do {                      \
    if (cond) SUCCEED();    \
    else FAIL_CHECK(msg);   \
  } while (0)
#define FL_REQUIRE(cond, msg) \
  do {                        \
    if (cond) SUCCEED();      \
    else FAIL(msg);           \
  } while (0)

namespace fl::compiled_c {
namespace {

namespace fc = fl::conformance;
namespace fs = std::filesystem;

#ifndef FL_FIXEDLIGHT_EXE
#error "FL_FIXEDLIGHT_EXE must name the fixedlight executable"
#endif
#ifndef FL_COMPILED_C_WORK_DIR
#error "FL_COMPILED_C_WORK_DIR must name a scratch directory"
#endif

// The reference runs llvmpipe (run_reference sets GALLIUM_DRIVER=llvmpipe and drops
// DRAW_USE_LLVM for its child); this process must pick the same driver before its first context.
void use_reference_driver() {
  setenv("GALLIUM_DRIVER", "llvmpipe", 1);
  unsetenv("DRAW_USE_LLVM");
}

std::string rgba_at(const fc::Frame& f, std::size_t i) {
  char b[64];
  std::snprintf(b, sizeof b, "rgba(%u, %u, %u, %u)", f.rgba[i * 4], f.rgba[i * 4 + 1], f.rgba[i * 4 + 2],
                f.rgba[i * 4 + 3]);
  return b;
}

std::string depth_value(uint32_t v) {
  char b[64];
  std::snprintf(b, sizeof b, "0x%06" PRIX32 " (%.9g)", v, v / 16777215.0);
  return b;
}

std::string where(const fc::Frame& f, std::size_t i) {
  const std::size_t x = i % static_cast<std::size_t>(f.width), y = i / static_cast<std::size_t>(f.width);
  return "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") [x from the left, y from the bottom; row " +
         std::to_string(f.height - 1 - static_cast<int>(y)) + " from the top]";
}

// "" when the frames are identical; else where they first differ, with both values.
// `what_a` / `what_b` name the two sides in the message.
std::string frame_difference(const fc::Frame& a, const fc::Frame& b, const std::string& what_a,
                             const std::string& what_b, bool compare_depth) {
  std::ostringstream m;
  if (a.width != b.width || a.height != b.height) {
    m << "the frame sizes differ: " << what_a << " " << a.width << "x" << a.height << ", " << what_b << " "
      << b.width << "x" << b.height;
    return m.str();
  }
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  if (a.rgba.size() != n * 4 || b.rgba.size() != n * 4) {
    m << "malformed RGBA data: " << what_a << " " << a.rgba.size() << " bytes, " << what_b << " " << b.rgba.size()
      << " bytes, for " << n << " pixels";
    return m.str();
  }
  std::size_t first = n, count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::memcmp(&a.rgba[i * 4], &b.rgba[i * 4], 4) != 0) {
      if (first == n) first = i;
      ++count;
    }
  if (count) {
    m << "colour: first differing " << where(a, first) << ": " << what_a << " " << rgba_at(a, first) << ", "
      << what_b << " " << rgba_at(b, first) << "; " << count << " of " << n << " pixels differ";
    return m.str();
  }
  if (!compare_depth) return {};
  if (a.depth.size() != b.depth.size()) {
    m << "depth: " << what_a << " has " << a.depth.size() << " depth values, " << what_b << " " << b.depth.size();
    return m.str();
  }
  first = n;
  count = 0;
  for (std::size_t i = 0; i < a.depth.size(); ++i)
    if (a.depth[i] != b.depth[i]) {
      if (first == n) first = i;
      ++count;
    }
  if (count) {
    m << "depth: first differing " << where(a, first) << ": " << what_a << " " << depth_value(a.depth[first]) << ", "
      << what_b << " " << depth_value(b.depth[first]) << "; " << count << " of " << n << " depth values differ";
    return m.str();
  }
  return {};
}

bool ends_frame(scenes::Fn f) {
  return f == scenes::Fn::Flush || f == scenes::Fn::Finish || f == scenes::Fn::glutSwapBuffers;
}

scenes::Scene load(const CompiledScene& cs) {
  try {
    return scenes::load_scene(cs.path);
  } catch (const std::exception& e) {
    FAIL("the parser rejects " << cs.name << " (which C compiled): " << e.what());
  }
  return {};
}

fc::ReferenceRun reference(const CompiledScene& cs) {
  fc::ReferenceOptions o;
  o.feedback = false;  // the frames come from the render pass alone
  fc::ReferenceRun ref = fc::run_reference(cs.path, o);
  INFO("reference renderer: " << ref.renderer << ", " << ref.version << ", " << ref.seconds << " s");
  FL_REQUIRE(ref.status == fc::ReferenceRun::Status::Ok,
                  cs.name << ": the reference " << fc::status_name(ref.status) << ": " << ref.message);
  return ref;
}

void check_compiled_c(const CompiledScene& cs) {
  use_reference_driver();
  const scenes::Scene scene = load(cs);
  const fc::ReferenceRun ref = reference(cs);
  const CompiledRun run = run_compiled_scene(cs.body);
  FL_REQUIRE(run.ok, cs.name << " compiled as C: " << run.message);

  // The window the C program opened is the one the parser read.
  FL_CHECK(run.width == scene.window_width,
                cs.name << ": the C program's window is " << run.width << " wide, the parser's " << scene.window_width);
  FL_CHECK(run.height == scene.window_height, cs.name << ": the C program's window is " << run.height
                                                           << " high, the parser's " << scene.window_height);
  FL_CHECK(run.display_mode == scene.display_mode,
                cs.name << ": the C program's display mode is " << run.display_mode << ", the parser's "
                        << scene.display_mode);
  FL_CHECK(run.renderer == ref.renderer,
                cs.name << ": this process renders with " << run.renderer << ", the reference with " << ref.renderer);

  // The C program captures its framebuffer at every glutSwapBuffers/glFlush/glFinish; the
  // parser's frames end at some of them (only glutSwapBuffers in a double-buffered window, one
  // frame for a glFlush right before another frame end) and maybe at the end of the body.
  std::vector<std::size_t> end_calls;  // call index of every frame-end call, in order
  for (std::size_t i = 0; i < scene.calls.size(); ++i)
    if (ends_frame(scene.calls[i].fn)) end_calls.push_back(i);
  FL_REQUIRE(run.frame_ends.size() == end_calls.size(),
                  cs.name << ": the C program reached " << run.frame_ends.size()
                          << " frame ends (glutSwapBuffers/glFlush/glFinish), the parser counts " << end_calls.size());
  const std::size_t expected = scene.frame_ends.size();
  std::vector<const fc::Frame*> frames;
  std::vector<std::string> ended_by;
  for (std::size_t k = 0; k < expected; ++k) {
    const std::size_t last_call = scene.frame_ends[k];  // the frame holds calls [0, last_call)
    const auto it = std::find(end_calls.begin(), end_calls.end(), last_call - 1);
    if (last_call > 0 && it != end_calls.end()) {
      const FrameEnd& e = run.frame_ends[static_cast<std::size_t>(it - end_calls.begin())];
      frames.push_back(&e.frame);
      ended_by.push_back(e.by);
    } else {
      FL_REQUIRE(k + 1 == expected, cs.name << ": the parser's frame " << k << " ends at call " << last_call
                                            << ", which is no frame-end call and not the end of the body");
      frames.push_back(&run.end_of_body);
      ended_by.push_back("the end of the body");
    }
  }
  if (!run.frame_ends.empty() && ended_by.back() != "the end of the body") {
    // No frame at the end: then nothing after the last frame end may have changed a pixel.
    const std::string d = frame_difference(run.end_of_body, run.frame_ends.back().frame, "the end of the body",
                                           "the last frame", scene.has_depth_buffer());
    FL_CHECK(d.empty(), cs.name << ": the parser ends no frame at the end of the body, but the framebuffer "
                                        "changed after the last frame end: "
                                     << d);
  }
  FL_REQUIRE(ref.frames.size() == expected,
                  cs.name << ": the reference returned " << ref.frames.size() << " frames, the scene has " << expected);

  for (std::size_t k = 0; k < expected; ++k) {
    const fc::Frame& r = ref.frames[k];
    if (scene.has_depth_buffer()) {
      FL_CHECK(r.depth.size() == static_cast<std::size_t>(r.width) * r.height,
                    cs.name << " frame " << k << ": the reference returned no depth buffer for a GLUT_DEPTH scene");
      FL_CHECK(frames[k]->depth.size() == static_cast<std::size_t>(frames[k]->width) * frames[k]->height,
                    cs.name << " frame " << k << ": the C program has no depth buffer for a GLUT_DEPTH scene");
    }
    const std::string d = frame_difference(*frames[k], r, "compiled C", "reference", true);
    FL_CHECK(d.empty(), cs.name << " frame " << k << " of " << expected << " (ended by " << ended_by[k]
                                     << "): compiled C and the reference differ: " << d);
  }
}

// ---- fixedlight render ----

struct ChildResult {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

ChildResult run_child(const std::vector<std::string>& args, const fs::path& log) {
  ChildResult r;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, copy[0].c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    r.output = "cannot start " + copy[0] + ": " + std::strerror(rc);
    return r;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.output = "killed by signal " + std::to_string(WTERMSIG(status)) + "\n";
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  r.output += text.str();
  return r;
}

std::string file_stem_for(const CompiledScene& cs) {
  std::string s = cs.name;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

void check_render_png(const CompiledScene& cs) {
  const scenes::Scene scene = load(cs);
  const fc::ReferenceRun ref = reference(cs);
  REQUIRE(ref.frames.size() == scene.frame_ends.size());
  const fs::path dir = fs::path(FL_COMPILED_C_WORK_DIR);
  fs::create_directories(dir);
  for (std::size_t k = 0; k < ref.frames.size(); ++k) {
    const std::string stem = file_stem_for(cs) + "_frame" + std::to_string(k);
    const fs::path png = dir / (stem + ".png");
    std::error_code ec;
    fs::remove(png, ec);
    const std::vector<std::string> args = {FL_FIXEDLIGHT_EXE, "render", cs.path, "--backend", "osmesa",
                                           "-o", png.string(), "--frame", std::to_string(k)};
    std::string command;
    for (const auto& a : args) command += (command.empty() ? "" : " ") + a;
    const ChildResult child = run_child(args, dir / (stem + ".log"));
    FL_REQUIRE(child.exit_code == 0, command << " exited with " << child.exit_code << ":\n" << child.output);
    fc::Frame image;
    try {
      const fc::Rgba8Image read = fc::read_png(png);
      image = {read.width, read.height, read.rgba, {}};
    } catch (const std::exception& e) {
      FL_REQUIRE(false, command << ": " << e.what());
    }
    const std::string d = frame_difference(image, ref.frames[k], "the PNG", "the reference", false);
    FL_CHECK(d.empty(), cs.name << " frame " << k << ": " << command << " wrote other pixels than the reference's frame: "
                                     << d);
  }
}

// ---- registration: two Catch2 tests per row of the generated table ----

class SceneTest : public Catch::ITestInvoker {
 public:
  SceneTest(const CompiledScene* scene, bool png) : scene_(scene), png_(png) {}
  void invoke() const override { png_ ? check_render_png(*scene_) : check_compiled_c(*scene_); }

 private:
  const CompiledScene* scene_;
  bool png_;
};

struct Registrar {
  std::deque<std::string> names;  // Catch keeps copies; these only have to live through registration
  Registrar() {
    for (std::size_t i = 0; i < kCompiledSceneCount; ++i) {
      const CompiledScene* s = &kCompiledScenes[i];
      names.push_back(std::string("compiled C: ") + s->name);
      Catch::AutoReg(new SceneTest(s, false), Catch::SourceLineInfo(__FILE__, __LINE__), "",
                     Catch::NameAndTags{names.back(), "[conformance][compiled_c]"});
      names.push_back(std::string("render PNG: ") + s->name);
      Catch::AutoReg(new SceneTest(s, true), Catch::SourceLineInfo(__FILE__, __LINE__), "",
                     Catch::NameAndTags{names.back(), "[conformance][render_png]"});
    }
  }
};

const Registrar registrar;

}  // namespace
}  // namespace fl::compiled_c

// The table must not be empty: the test scenes of conformance/tests/scenes are always there.
TEST_CASE("compiled C: the generated scene table", "[conformance][compiled_c]") {
  REQUIRE(fl::compiled_c::kCompiledSceneCount > 0);
  for (std::size_t i = 0; i < fl::compiled_c::kCompiledSceneCount; ++i) {
    const auto& s = fl::compiled_c::kCompiledScenes[i];
    INFO(s.name << " -> " << s.function);
    CHECK(std::filesystem::exists(s.path));
    CHECK(s.body != nullptr);
  }
}
