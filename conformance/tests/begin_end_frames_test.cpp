// Frames that end between glBegin and glEnd, and scenes that end there (GL 2.1 section 2.6.3:
// glFlush, glFinish, glReadPixels and glRenderMode are INVALID_OPERATION inside glBegin/glEnd).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "fixedlight/conformance/compare.h"
#include "fixedlight/conformance/engine_backend.h"
#include "fixedlight/conformance/reference.h"
#include "fixedlight/scenes/parser.h"

namespace fc = fl::conformance;
namespace fs = std::filesystem;
using fl::Arithmetic;
using fl::GLError;

namespace {

constexpr const char* kSwapInside =
    "glutInitWindowSize(32, 32);\n"
    "glClearColor(1, 0, 0, 1); glClear(GL_COLOR_BUFFER_BIT);\n"
    "glutSwapBuffers();\n"                                                             // frame 0: red
    "glClearColor(0, 1, 0, 1); glClear(GL_COLOR_BUFFER_BIT);\n"
    "glBegin(GL_TRIANGLES); glVertex2f(-1, -1); glVertex2f(1, -1); glVertex2f(0, 1);\n"
    "glutSwapBuffers();\n"                                                             // frame 1: inside
    "glEnd();\n"
    "glutSwapBuffers();\n";                                                            // frame 2: green, white

fs::path write_scene(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST_CASE("a frame that ends inside glBegin/glEnd shows the frame read before it, and its error waits for glEnd",
          "[conformance][begin-end]") {
  const auto scene = fl::scenes::parse_scene(kSwapInside, "swap_inside.scn");
  REQUIRE(scene.frame_ends.size() == 3);
  // The parser says what happens, at the glutSwapBuffers.
  bool noted = false;
  for (const auto& n : scene.notes)
    if (n.kind == "frames that end inside glBegin/glEnd") noted = n.first.line == 6;
  CHECK(noted);

  const auto run = fc::run_engine<Arithmetic::Float>(scene, {});
  REQUIRE(run.frames.size() == 3);
  CHECK(run.frames[1].rgba8 == run.frames[0].rgba8);  // not the green clear, not the triangle
  CHECK(run.frames[0].rgba8[0] == 255);
  CHECK(run.frames[2].rgba8[1] == 255);             // the clear and the triangle, after glEnd
  CHECK(run.frames[2].rgba8 != run.frames[0].rgba8);
  // glutSwapBuffers' glFlush inside glBegin/glEnd: INVALID_OPERATION, first read after glEnd.
  std::size_t end_call = 0;
  for (std::size_t i = 0; i < scene.calls.size(); ++i)
    if (scene.calls[i].fn == fl::scenes::Fn::End) end_call = i;
  CHECK(run.log.errors.at(end_call) == GLError::InvalidOperation);
  for (std::size_t i = 0; i < scene.calls.size(); ++i)
    if (i != end_call) CHECK(run.log.errors[i] == GLError::NoError);
}

TEST_CASE("the first frame ending inside glBegin/glEnd shows the zeroed window", "[conformance][begin-end]") {
  const auto scene = fl::scenes::parse_scene(
      "glutInitWindowSize(8, 8);\nglClearColor(1, 1, 1, 1); glClear(GL_COLOR_BUFFER_BIT);\n"
      "glBegin(GL_POINTS); glVertex2f(0, 0); glutSwapBuffers(); glEnd();\n",
      "first_inside.scn");
  const auto run = fc::run_engine<Arithmetic::Float>(scene, {});
  REQUIRE(run.frames.size() >= 1);
  for (uint8_t b : run.frames[0].rgba8) CHECK(b == 0);
}

TEST_CASE("a scene that ends inside glBegin/glEnd has no feedback on either side", "[conformance][begin-end]") {
  const std::string text =
      "glutInitWindowSize(16, 16);\nglClear(GL_COLOR_BUFFER_BIT);\n"
      "glBegin(GL_TRIANGLES); glVertex2f(-1, -1); glVertex2f(1, -1); glVertex2f(0, 1); glEnd();\n"
      "glBegin(GL_POINTS); glVertex2f(0, 0);\n";
  const auto scene = fl::scenes::parse_scene(text, "ends_inside.scn");
  bool noted = false;
  for (const auto& n : scene.notes) noted = noted || n.kind == "scene ends inside glBegin/glEnd";
  CHECK(noted);
  const auto run = fc::run_engine<Arithmetic::Float>(scene, {});
  CHECK(run.feedback.empty());
  // The same scene with the glEnd has its feedback.
  const auto closed = fl::scenes::parse_scene(text + "glEnd();\n", "closed.scn");
  CHECK_FALSE(fc::run_engine<Arithmetic::Float>(closed, {}).feedback.empty());

  const fs::path file = write_scene("fixedlight_ends_inside.scn", text);
  const fc::ReferenceRun ref = fc::run_reference(file, {});
  REQUIRE(ref.status == fc::ReferenceRun::Status::Ok);
  CHECK(ref.feedback.empty());
  fs::remove(file);
}

TEST_CASE("the reference survives a frame that ended inside glBegin/glEnd and agrees with the engine",
          "[conformance][begin-end]") {
  // Mesa 22.3's OSMesaDestroyContext crashed on vertices vbo still held after such a frame.
  const fs::path file = write_scene("fixedlight_swap_inside.scn",
                                    "glutInitWindowSize(32, 32);\nglClear(GL_COLOR_BUFFER_BIT);\n"
                                    "glBegin(GL_TRIANGLES); glVertex2f(-1, -1); glVertex2f(1, -1); glVertex2f(0, 1);\n"
                                    "glutSwapBuffers();\nglEnd();\n");
  const fc::ReferenceRun ref = fc::run_reference(file, {});
  CHECK(ref.status == fc::ReferenceRun::Status::Ok);
  CHECK(ref.message.empty());
  const fc::SceneComparison c = fc::compare_scene(file, {});
  CHECK(c.verdict == fc::Verdict::Pass);
  CHECK(c.reason.find("GL error") == std::string::npos);
  fs::remove(file);

  const fs::path swap = write_scene("fixedlight_swap_inside_3.scn", kSwapInside);
  CHECK(fc::compare_scene(swap, {}).verdict == fc::Verdict::Pass);
  fs::remove(swap);
}
