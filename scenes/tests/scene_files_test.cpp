// The scene files under tests/data (and the corpus): the valid ones parse to what they say, the
// invalid ones fail with the error their first line names.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fixedlight/scenes/parser.h"

using namespace fl::scenes;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> scene_files(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".scn") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const fs::path kData = FL_SCENES_TEST_DATA_DIR;

Scene load(const char* name) { return load_scene(kData / "c_valid" / name); }

}  // namespace

TEST_CASE("every valid test scene and corpus scene parses", "[scenes][files]") {
  auto files = scene_files(kData / "c_valid");
  REQUIRE(files.size() >= 8);
  for (const fs::path& f : scene_files(FL_SCENES_CORPUS_DIR)) files.push_back(f);
  for (const fs::path& f : files) {
    INFO(f.string());
    const Scene s = load_scene(f);
    CHECK(s.path == f.string());
    CHECK_FALSE(s.frame_ends.empty());
  }
}

TEST_CASE("every invalid test scene fails with the error of its first line", "[scenes][files][errors]") {
  const auto files = scene_files(kData / "c_invalid");
  REQUIRE(files.size() >= 20);
  for (const fs::path& f : files) {
    INFO(f.string());
    std::ifstream in(f);
    std::string first;
    std::getline(in, first);
    const std::string prefix = "// error: ";
    REQUIRE(first.rfind(prefix, 0) == 0);
    std::string expected = f.string() + ":" + first.substr(prefix.size());
    // "$FILE" in the expectation stands for the file's own path.
    for (std::size_t at; (at = expected.find("$FILE")) != std::string::npos;) expected.replace(at, 5, f.string());
    const std::size_t colon = expected.find(": ", f.string().size() + 1);
    expected.insert(colon, ": error");
    std::string actual = "(no error)";
    try {
      load_scene(f);
    } catch (const ParseError& e) {
      actual = e.what();
    }
    CHECK(actual == expected);
  }
}

TEST_CASE("the test scenes parse to what they describe", "[scenes][files]") {
  SECTION("lit_sphere: window, depth buffer, one frame ending at glFlush") {
    const Scene s = load("lit_sphere.scn");
    CHECK(s.window_width == 500);
    CHECK(s.window_height == 500);
    CHECK(s.has_depth_buffer());
    CHECK(s.arrays.size() == 3);
    CHECK(s.calls.back().fn == Fn::Flush);
    CHECK(s.frame_ends == std::vector<std::size_t>{s.calls.size()});
    // glOrtho(-1.5, 1.5, -1.5*(GLfloat)500/(GLfloat)500, ...): float arithmetic promoted to double.
    const auto ortho = std::find_if(s.calls.begin(), s.calls.end(), [](const Call& c) { return c.fn == Fn::Ortho; });
    REQUIRE(ortho != s.calls.end());
    CHECK(ortho->args[2].real == -1.5);
  }
  SECTION("frames: three frames, the last one ended by the end of the file") {
    const Scene s = load("frames.scn");
    CHECK(s.window_width == 64);
    CHECK(s.window_height == 32);
    CHECK(s.display_mode == kGlutDouble);
    CHECK(s.frame_ends == std::vector<std::size_t>{3, 6, 8});
  }
  SECTION("gl_errors: every call is recorded") {
    const Scene s = load("gl_errors.scn");
    CHECK(s.calls.size() == 36);
    CHECK(s.frame_ends == std::vector<std::size_t>{36});
  }
  SECTION("vertex_arrays: offsets and casts reach the calls") {
    const Scene s = load("vertex_arrays.scn");
    const auto color = std::find_if(s.calls.rbegin(), s.calls.rend(),
                                    [](const Call& c) { return c.fn == Fn::ColorPointer; });
    REQUIRE(color != s.calls.rend());
    CHECK(s.arrays[color->args[3].array].name == "interleaved");
    CHECK(color->args[3].offset == 3);
    CHECK(s.calls.back().fn == Fn::Finish);
  }
  SECTION("declarations: sizes and zero fill") {
    const Scene s = load("declarations.scn");
    const auto find = [&](const char* name) {
      return *std::find_if(s.arrays.begin(), s.arrays.end(), [&](const ArrayDecl& a) { return a.name == name; });
    };
    CHECK(find("zero_filled").count == 8);
    CHECK(find("zero_filled").value(7) == 0.0);
    CHECK(find("second").count == 2);
    CHECK(find("sized_by_expression").count == 4);
    CHECK(find("from_elements").value(0) == 0.0);
    CHECK(find("from_elements").value(1) == 4.0);
    CHECK(find("a_signed_char").type == ElementType::Byte);
  }
}

TEST_CASE("load_scene reports unreadable and oversized files at line 0", "[scenes][files][limits]") {
  const fs::path dir = fs::path(FL_SCENES_WORK_DIR) / "load_scene_test";
  fs::create_directories(dir);
  const fs::path missing = dir / "missing.scn";
  fs::remove(missing);
  try {
    load_scene(missing);
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(e.where().line == 0);
    CHECK(std::string(e.what()) == missing.string() + ": error: cannot read the file: No such file or directory");
  }
  // A sparse file just above the limit: rejected from its size, without reading it.
  const fs::path big = dir / "big.scn";
  { std::ofstream(big).put(' '); }
  fs::resize_file(big, std::uintmax_t{256} * 1024 * 1024 + 1);
  try {
    load_scene(big);
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(std::string(e.what()) == big.string() + ": error: file is larger than the limit of 256 MiB (268435457 bytes)");
  }
  fs::remove(big);
}
