// The draw module's segments (draw_split.h) against worked examples of Mesa 22.3's
// draw_split_tmp.h, and the property that the pieces decompose as the whole draw does.
#include <GL/gl.h>

#include <catch2/catch.hpp>

#include <tuple>
#include <vector>

#include "fixedlight/raster/draw_pipeline.h"
#include "fixedlight/raster/draw_split.h"

using namespace fl::raster;

namespace {

using Piece = std::tuple<uint32_t, uint32_t>;  // start, count

std::vector<Piece> pieces(uint32_t mode, uint32_t count, DrawPath path, uint32_t elements_limit = 4096) {
  std::vector<Piece> out;
  for (const Segment& g : split_draw(mode, count, path, false, elements_limit)) out.emplace_back(g.start, g.count);
  return out;
}

// Every primitive of the pieces, as vertex positions of the whole draw.
std::vector<std::tuple<int, uint16_t, uint32_t, uint32_t, uint32_t>> pieces_primitives(uint32_t mode, uint32_t n,
                                                                                        DrawPath path) {
  std::vector<std::tuple<int, uint16_t, uint32_t, uint32_t, uint32_t>> out;
  for (const Segment& g : split_draw(mode, n, path))
    for (const Primitive& p : decompose_segment(g))
      out.emplace_back(p.count, p.flags, g.vertex(p.v[0]), p.count > 1 ? g.vertex(p.v[1]) : 0,
                       p.count > 2 ? g.vertex(p.v[2]) : 0);
  return out;
}

}  // namespace

TEST_CASE("draw split: the pieces of long array draws", "[raster][split]") {
  using P = std::vector<Piece>;
  CHECK(pieces(GL_TRIANGLE_STRIP, 10000, DrawPath::Arrays) == P{{0, 4096}, {4094, 4096}, {8188, 1812}});
  CHECK(pieces(GL_QUAD_STRIP, 10000, DrawPath::Arrays) == P{{0, 4096}, {4094, 4096}, {8188, 1812}});
  CHECK(pieces(GL_TRIANGLES, 10000, DrawPath::Arrays) == P{{0, 4095}, {4095, 4095}, {8190, 1809}});
  CHECK(pieces(GL_LINE_STRIP, 10000, DrawPath::Arrays) == P{{0, 4096}, {4095, 4096}, {8190, 1810}});
  CHECK(pieces(GL_TRIANGLE_FAN, 5000, DrawPath::Arrays) ==
        P{{0, 1024}, {1022, 1024}, {2044, 1024}, {3066, 1024}, {4088, 912}});
  CHECK(pieces(GL_LINE_LOOP, 5000, DrawPath::Arrays) ==
        P{{0, 1023}, {1022, 1023}, {2044, 1023}, {3066, 1023}, {4088, 912}});
  // Up to 4096 vertices a draw is one piece in its own mode, fans and loops too.
  CHECK(pieces(GL_TRIANGLE_FAN, 4096, DrawPath::Arrays) == P{{0, 4096}});
  CHECK(split_draw(GL_LINE_LOOP, 4096, DrawPath::Arrays).front().mode == GL_LINE_LOOP);
  // Whole primitives only: two trailing vertices of a triangle list are not fetched.
  CHECK(pieces(GL_TRIANGLES, 11, DrawPath::Arrays) == P{{0, 9}});
  CHECK(split_draw(GL_TRIANGLES, 2, DrawPath::Arrays).empty());
}

TEST_CASE("draw split: the pieces of long indexed draws, and glBegin/glEnd", "[raster][split]") {
  using P = std::vector<Piece>;
  CHECK(pieces(GL_TRIANGLE_STRIP, 5000, DrawPath::Elements) ==
        P{{0, 1024}, {1022, 1024}, {2044, 1024}, {3066, 1024}, {4088, 912}});
  CHECK(pieces(GL_TRIANGLES, 5000, DrawPath::Elements).front() == Piece{0, 1023});
  CHECK(pieces(GL_TRIANGLE_STRIP, 3000, DrawPath::Elements) == P{{0, 3000}});  // vsplit_primitive's direct path
  // The direct path: 16-bit indices from 0 whose range is no wider than the draw; else pieces.
  CHECK(elements_piece_limit(2, 0, 2999, 3000) == 4096);
  CHECK(elements_piece_limit(4, 0, 2999, 3000) == 1024);
  CHECK(elements_piece_limit(1, 0, 200, 300) == 1024);
  CHECK(elements_piece_limit(2, 1, 3000, 3000) == 1024);
  CHECK(elements_piece_limit(2, 0, 5998, 3000) == 1024);
  CHECK(pieces(GL_QUAD_STRIP, 3000, DrawPath::Elements, elements_piece_limit(4, 0, 2999, 3000)) ==
        P{{0, 1024}, {1022, 1024}, {2044, 956}});
  CHECK(pieces(GL_QUAD_STRIP, 1024, DrawPath::Elements, 1024) == P{{0, 1024}});
  CHECK(pieces(GL_TRIANGLE_STRIP, 10000, DrawPath::Immediate) == P{{0, 10000}});
  CHECK(pieces(GL_TRIANGLES, 10000, DrawPath::Immediate).size() == 3);
}

TEST_CASE("draw split: fans restart from the first vertex, loops close on the last piece", "[raster][split]") {
  const auto fan = split_draw(GL_TRIANGLE_FAN, 5000, DrawPath::Arrays);
  CHECK(!fan[0].spoke);
  CHECK(fan[1].spoke);
  CHECK(fan[1].vertex(0) == 0);
  CHECK(fan[1].vertex(1) == 1023);
  CHECK(fan[1].path == DrawPath::Elements);  // re-indexed pieces reach llvmpipe's setup indexed
  const auto loop = split_draw(GL_LINE_LOOP, 5000, DrawPath::Arrays);
  for (const Segment& g : loop) CHECK(g.mode == GL_LINE_STRIP);
  CHECK(!loop[3].close);
  CHECK(loop.back().close);
  CHECK(loop.back().vertex(loop.back().vertices() - 1) == 0);
  // Known reference defect llvmpipe-split-indexed-loop-chords: indexed pieces stay loops.
  CHECK(split_draw(GL_LINE_LOOP, 5000, DrawPath::Elements, true).front().mode == GL_LINE_LOOP);
  CHECK(split_draw(GL_LINE_LOOP, 5000, DrawPath::Arrays, true).front().mode == GL_LINE_STRIP);
}

TEST_CASE("draw split: the pieces decompose as the whole draw does", "[raster][split]") {
  for (const uint32_t mode : {GL_POINTS, GL_LINES, GL_LINE_STRIP, GL_LINE_LOOP, GL_TRIANGLES, GL_TRIANGLE_STRIP,
                              GL_TRIANGLE_FAN, GL_QUADS, GL_QUAD_STRIP, GL_POLYGON}) {
    for (const uint32_t n : {4096u, 4097u, 5000u, 9001u, 12290u}) {
      for (const DrawPath path : {DrawPath::Arrays, DrawPath::Elements}) {
        INFO("mode " << mode << ", " << n << " vertices, path " << int(path));
        const auto whole = decompose(mode, n);
        auto split = pieces_primitives(mode, n, path);
        REQUIRE(split.size() == whole.size());
        for (std::size_t i = 0; i < whole.size(); ++i) {
          const Primitive& p = whole[i];
          auto expected = std::make_tuple(int(p.count), p.flags, p.v[0], p.count > 1 ? p.v[1] : 0u,
                                          p.count > 2 ? p.v[2] : 0u);
          // A polygon piece's first triangle resets the stipple, as Mesa's decomposition does
          // at every piece (the only flag a split changes).
          if (mode == GL_POLYGON) std::get<1>(split[i]) &= uint16_t(~kResetStipple), std::get<1>(expected) &= uint16_t(~kResetStipple);
          REQUIRE(split[i] == expected);
        }
      }
    }
  }
}
