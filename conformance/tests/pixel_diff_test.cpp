// The pixel diff, its pictures and the image files, on hand-made frames; and compare's report
// folder on a real scene.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "fixedlight/conformance/compare.h"
#include "fixedlight/conformance/image_io.h"
#include "fixedlight/conformance/pixel_diff.h"
#include "fixedlight/raster/raster_constants.h"

namespace fc = fl::conformance;
namespace fs = std::filesystem;
using fl::raster::Framebuffer;

namespace {

// A 4 x 2 pair: the engine's framebuffer (y down) and a reference frame (y up), both cleared to
// (10, 20, 30, 255) with depth 1000, engine pixels marked drawn where set.
struct Pair {
  Framebuffer engine{4, 2, true};
  fc::Frame reference{4, 2, std::vector<uint8_t>(4 * 2 * 4), std::vector<uint32_t>(4 * 2, 1000)};
  Pair() {
    for (std::size_t i = 0; i < 8; ++i) {
      const uint8_t bg[4] = {10, 20, 30, 255};
      for (int k = 0; k < 4; ++k) engine.rgba8[i * 4 + k] = engine.background[i * 4 + k] = reference.rgba[i * 4 + k] = bg[k];
      engine.depth[i] = 1000;
    }
  }
  // GL window coordinates (y up) for both.
  uint8_t* e(int x, int y) { return &engine.rgba8[engine.index(x, 1 - y) * 4]; }
  uint8_t* r(int x, int y) { return &reference.rgba[(y * 4 + x) * 4]; }
  void drawn(int x, int y) { ++engine.writes[engine.index(x, 1 - y)]; }
};

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("fixedlight-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("pixel diff counts, worst pixel and coverage mismatches", "[conformance][pixels]") {
  Pair p;
  // (0, 0): drawn by both, 1 LSB apart in green. (The reference's coverage is known only by
  // its pixel differing from the clear colour.)
  p.drawn(0, 0);
  p.e(0, 0)[1] = 51;
  p.r(0, 0)[1] = 50;
  // (2, 1): drawn by both, 7 LSB apart in blue.
  p.drawn(2, 1);
  p.e(2, 1)[2] = 67;
  p.r(2, 1)[2] = 60;
  // (3, 0): drawn by the reference only.
  p.r(3, 0)[0] = 200;
  // (1, 1): depth differs by 5 steps, colour equal.
  p.engine.depth[p.engine.index(1, 0)] = 1005;

  const auto diffs = fc::diff_frames({p.engine}, {p.reference});
  REQUIRE(diffs.size() == 1);
  const fc::PixelDiff& d = diffs[0];
  CHECK(d.pixels == 8);
  CHECK(d.identical == 5);
  CHECK(d.within_one == 6);
  CHECK(d.max_diff[0] == 190);
  CHECK(d.max_diff[1] == 1);
  CHECK(d.max_diff[2] == 7);
  CHECK(d.max_diff[3] == 0);
  CHECK(d.coverage_mismatches == 1);
  CHECK(d.worst_x == 3);
  CHECK(d.worst_y == 0);
  CHECK(d.worst_engine[0] == 10);
  CHECK(d.worst_reference[0] == 200);
  REQUIRE(d.has_depth);
  CHECK(d.depth_identical == 7);
  CHECK(d.max_depth_diff == 5);
  CHECK(d.worst_depth_x == 1);
  CHECK(d.worst_depth_y == 1);
  CHECK_FALSE(d.pass());

  SECTION("the heatmap classifies each pixel") {
    const fc::Rgba8Image h = fc::difference_heatmap(p.engine, p.reference);
    REQUIRE(h.width == 4);
    REQUIRE(h.height == 2);
    auto at = [&](int x, int y) {
      const uint8_t* q = &h.rgba[(y * 4 + x) * 4];
      return std::array<int, 4>{q[0], q[1], q[2], q[3]};
    };
    CHECK(at(0, 0) == std::array<int, 4>{255, 255, 0, 255});            // 1 LSB: yellow
    CHECK(at(2, 1) == std::array<int, 4>{128 + 4 * 7, 0, 0, 255});       // 7 LSB: red
    CHECK(at(3, 0) == std::array<int, 4>{255, 0, 255, 255});            // one backend only: magenta
    CHECK(at(1, 1) == std::array<int, 4>{0, 255, 255, 255});            // depth only: cyan
    const int luma = (54 * 10 + 183 * 20 + 19 * 30) >> 8;
    CHECK(at(1, 0) == std::array<int, 4>{luma / 4, luma / 4, luma / 4, 255});  // identical: dim grey
  }
  SECTION("the signed difference is engine minus reference") {
    const fc::FloatImage s = fc::signed_difference(p.engine, p.reference);
    REQUIRE(s.width == 4);
    REQUIRE(s.depth.size() == 8);
    CHECK(s.rgba[(0 * 4 + 0) * 4 + 1] == Approx(1.0 / 255.0));
    CHECK(s.rgba[(1 * 4 + 2) * 4 + 2] == Approx(7.0 / 255.0));
    CHECK(s.rgba[(0 * 4 + 3) * 4 + 0] == Approx(-190.0 / 255.0));
    CHECK(s.rgba[(1 * 4 + 1) * 4 + 0] == 0.0f);
    CHECK(s.depth[1 * 4 + 1] == Approx(5.0 / fl::raster::kDepthMax));
    CHECK(s.depth[0] == 0.0f);
  }
  SECTION("frames of different sizes give no pictures") {
    fc::Frame other = p.reference;
    other.width = 2;
    other.height = 4;
    CHECK(fc::difference_heatmap(p.engine, other).width == 0);
    CHECK(fc::signed_difference(p.engine, other).rgba.empty());
  }
}

TEST_CASE("PNG and EXR files read back as written, bottom row first", "[conformance][images]") {
  const fs::path dir = temp_dir("images");
  fc::Rgba8Image png{3, 2, {}};
  for (int i = 0; i < 3 * 2 * 4; ++i) png.rgba.push_back(static_cast<uint8_t>(i * 10));
  fc::write_png(dir / "a.png", png);
  const fc::Rgba8Image back = fc::read_png(dir / "a.png");
  CHECK(back.width == 3);
  CHECK(back.height == 2);
  CHECK(back.rgba == png.rgba);

  fc::FloatImage exr;
  exr.width = 3;
  exr.height = 2;
  for (int i = 0; i < 3 * 2 * 4; ++i) exr.rgba.push_back(float(i) / 7.0f - 1.0f);
  for (int i = 0; i < 3 * 2; ++i) exr.depth.push_back(float(i) / 5.0f);
  fc::write_exr(dir / "a.exr", exr);
  const fc::FloatImage eback = fc::read_exr(dir / "a.exr");
  CHECK(eback.width == 3);
  CHECK(eback.height == 2);
  CHECK(eback.rgba == exr.rgba);
  CHECK(eback.depth == exr.depth);

  CHECK_THROWS_WITH(fc::read_png(dir / "a.exr"), Catch::Contains("a.exr: not a PNG file"));
  CHECK_THROWS_WITH(fc::write_png(dir / "missing" / "b.png", png), Catch::Contains("b.png: cannot write: No such file or directory"));
  CHECK_FALSE(fs::exists(dir / "missing"));
  fs::remove_all(dir);
}

TEST_CASE("compare's report folder holds both images, the heatmap and the signed difference",
          "[conformance][report]") {
  const fs::path dir = temp_dir("report");
  fc::CompareOptions o;
  o.keep_images = true;
  const fc::SceneComparison c = fc::compare_scene(fs::path(FL_TEST_SCENES_DIR) / "frames.scn", o);
  REQUIRE(c.verdict == fc::Verdict::Pass);
  REQUIRE(c.engine_images.size() == c.frames);
  REQUIRE(c.reference_images.size() == c.frames);
  const auto files = fc::write_comparison_report(dir / "frames", c);
  CHECK(files.size() == 2 + 4 * c.frames);
  for (std::size_t k = 0; k < c.frames; ++k) {
    const std::string f = "frame-" + std::to_string(k);
    const fc::Rgba8Image ref = fc::read_png(dir / "frames" / (f + "-reference.png"));
    const fc::Rgba8Image ours = fc::read_png(dir / "frames" / (f + "-engine.png"));
    const fc::Rgba8Image heat = fc::read_png(dir / "frames" / (f + "-heatmap.png"));
    const fc::FloatImage diff = fc::read_exr(dir / "frames" / (f + "-difference.exr"));
    CHECK(ref.rgba == c.reference_images[k].rgba);
    CHECK(ours.rgba == fc::to_rgba8_image(c.engine_images[k]).rgba);
    CHECK(heat.width == c.width);
    CHECK(diff.width == c.width);
    CHECK(diff.height == c.height);
    // The scene passes bit for bit: the signed difference is zero everywhere.
    CHECK(std::count(diff.rgba.begin(), diff.rgba.end(), 0.0f) == std::ptrdiff_t(diff.rgba.size()));
  }
  CHECK(fs::exists(dir / "frames" / "comparison.json"));
  CHECK(fs::exists(dir / "frames" / "comparison.txt"));
  fs::remove_all(dir);
}
