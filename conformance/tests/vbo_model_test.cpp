// The vbo model's flush decisions, call by call, against what Mesa 22.3's vbo_exec_api.c does.
#include <catch2/catch.hpp>

#include <GL/gl.h>

#include "fixedlight/conformance/vbo_model.h"

using fl::conformance::VboModel;

namespace {

// glBegin; n x (glColor3f, glVertex3f); glEnd. Returns whether anything flushed on the way.
bool primitive(VboModel& v, int vertices) {
  bool flushed = v.begin(GL_TRIANGLES);
  for (int i = 0; i < vertices; ++i) {
    flushed |= v.attribute(VboModel::kColor, 3, true);
    flushed |= v.attribute(VboModel::kPosition, 3, true);
    v.vertex();
  }
  v.end();
  return flushed;
}

}  // namespace

TEST_CASE("vbo: attributes of the same size between primitives do not flush", "[conformance][vbo]") {
  VboModel v;
  CHECK_FALSE(primitive(v, 4));
  CHECK_FALSE(v.attribute(VboModel::kColor, 3, false));
  CHECK_FALSE(v.attribute(VboModel::kColor, 3, false));
  CHECK_FALSE(primitive(v, 4));
  // Fewer components only shrink the active size.
  CHECK_FALSE(v.attribute(VboModel::kColor, 2, false));
  CHECK(v.components(VboModel::kColor) == 3);
}

TEST_CASE("vbo: a growing vertex format flushes the stored primitives", "[conformance][vbo]") {
  VboModel v;
  CHECK_FALSE(primitive(v, 4));
  CHECK(v.attribute(VboModel::kNormal, 3, false));        // new attribute
  CHECK_FALSE(primitive(v, 4));
  CHECK(v.attribute(VboModel::kColor, 4, false));         // 3 -> 4 components
  CHECK_FALSE(v.attribute(VboModel::kColor, 4, false));   // nothing stored since
  CHECK(v.wraps() == 0);
}

TEST_CASE("vbo: a state change flushes once and resets the format", "[conformance][vbo]") {
  VboModel v;
  CHECK_FALSE(v.state_change());  // nothing stored
  primitive(v, 3);
  CHECK(v.state_change());
  CHECK_FALSE(v.state_change());  // already flushed
  CHECK(v.components(VboModel::kColor) == 0);
  CHECK(v.components(VboModel::kPosition) == 0);
}

TEST_CASE("vbo: glBegin after attributes without a position isolates them", "[conformance][vbo]") {
  VboModel v;
  CHECK_FALSE(v.attribute(VboModel::kColor, 3, false));  // empty buffer: nothing to flush
  CHECK_FALSE(v.begin(GL_TRIANGLES));                                // flushes nothing, but resets the format
  CHECK(v.components(VboModel::kColor) == 0);
  v.attribute(VboModel::kPosition, 3, true);
  v.vertex();
  v.end();
  // The colour is new to the format again: the primitive before is flushed.
  CHECK(v.attribute(VboModel::kColor, 3, false));
}

TEST_CASE("vbo: a new attribute outside glBegin/glEnd after more than 8 vertices starts a fresh format",
          "[conformance][vbo]") {
  VboModel v;
  primitive(v, 9);
  CHECK(v.attribute(VboModel::kNormal, 3, false));
  CHECK(v.components(VboModel::kNormal) == 3);
  CHECK(v.components(VboModel::kColor) == 0);     // reset: colour and position are new again
  CHECK(v.components(VboModel::kPosition) == 0);
  VboModel w;
  primitive(w, 8);
  CHECK(w.attribute(VboModel::kNormal, 3, false));
  CHECK(w.components(VboModel::kColor) == 3);     // 8 vertices: the format is kept
}

TEST_CASE("vbo: an upgrade in the middle of a primitive splits it", "[conformance][vbo]") {
  VboModel v;
  v.begin(GL_POLYGON);
  for (int i = 0; i < 3; ++i) {
    v.attribute(VboModel::kPosition, 3, true);
    v.vertex();
  }
  CHECK(v.attribute(VboModel::kColor, 4, true));  // the polygon's first 3 vertices are drawn
  auto w = v.take_wrap();
  REQUIRE(w);
  CHECK(w->mode == GL_POLYGON);
  CHECK(w->first == 0);
  CHECK(w->count == 3);
  CHECK(w->draws);
  CHECK(w->copies == 2);  // the first vertex and the last go on
  CHECK(w->copied[0] == 0);
  CHECK(w->copied[1] == 2);
  CHECK_FALSE(w->next_begins);
  CHECK_FALSE(v.take_wrap());  // taken once
  // The next upgrade finds only the copies: vbo copies them again and draws nothing.
  v.attribute(VboModel::kNormal, 3, true);
  w = v.take_wrap();
  REQUIRE(w);
  CHECK_FALSE(w->draws);
  CHECK(w->copies == 2);
  CHECK(v.wraps() == 2);
  // An upgrade with no vertex in the primitive yet does not split.
  VboModel e;
  e.begin(GL_TRIANGLES);
  e.attribute(VboModel::kColor, 4, true);
  CHECK_FALSE(e.take_wrap());
}

TEST_CASE("vbo: the vertices a split copies, by mode (vbo_copy_vertices)", "[conformance][vbo]") {
  using fl::conformance::vbo_wrap;
  CHECK(vbo_wrap(GL_POINTS, 5, true, 5).copies == 0);
  CHECK(vbo_wrap(GL_LINES, 5, true, 5).copies == 1);
  CHECK(vbo_wrap(GL_TRIANGLES, 5, true, 5).copies == 2);
  CHECK(vbo_wrap(GL_QUADS, 5, true, 5).copies == 1);
  CHECK(vbo_wrap(GL_LINE_STRIP, 5, true, 5).copied[0] == 4);
  // A triangle strip is drawn to an even count and goes on from the last three.
  const auto strip = vbo_wrap(GL_TRIANGLE_STRIP, 5, true, 5);
  CHECK(strip.count == 4);
  CHECK(strip.copies == 3);
  CHECK(strip.copied[0] == 2);
  // Two vertices of a fan are only copied, nothing is drawn (the buffer holds nothing more).
  CHECK_FALSE(vbo_wrap(GL_TRIANGLE_FAN, 2, true, 2).draws);
  CHECK(vbo_wrap(GL_TRIANGLE_FAN, 2, true, 2).next_begins);
  CHECK(vbo_wrap(GL_TRIANGLE_FAN, 2, true, 6).draws);  // primitives before it are drawn too
  // A loop's first section is a strip of all its vertices; a later one leaves the first out, and
  // Mesa copies the vertex before the last (its count is the shortened one).
  const auto loop1 = vbo_wrap(GL_LINE_LOOP, 4, true, 4);
  CHECK(loop1.mode == GL_LINE_STRIP);
  CHECK(loop1.first == 0);
  CHECK(loop1.count == 4);
  CHECK(loop1.copied[1] == 3);
  const auto loop2 = vbo_wrap(GL_LINE_LOOP, 4, false, 4);
  CHECK(loop2.first == 1);
  CHECK(loop2.count == 3);
  CHECK(loop2.copies == 2);
  CHECK(loop2.copied[0] == 0);
  CHECK(loop2.copied[1] == 2);
}

TEST_CASE("vbo: the active size follows a shrink but not a regrowth within the stored size", "[conformance][vbo]") {
  VboModel v;
  bool keeps = true;
  v.begin(GL_TRIANGLES);
  CHECK_FALSE(v.attribute(VboModel::kColor, 3, true, &keeps));  // glColor3f: new, 3 wide
  CHECK_FALSE(keeps);
  v.attribute(VboModel::kPosition, 3, true);
  v.vertex();
  v.attribute(VboModel::kColor, 4, true, &keeps);                // glColor4f: grows to 4
  CHECK_FALSE(keeps);
  v.attribute(VboModel::kColor, 3, true, &keeps);                // glColor3f: shrinks, alpha reset to 1
  CHECK_FALSE(keeps);
  CHECK(v.active_components(VboModel::kColor) == 3);
  CHECK_FALSE(v.attribute(VboModel::kColor, 4, true, &keeps));   // glColor4f: writes 4, active stays 3
  CHECK(v.active_components(VboModel::kColor) == 3);
  CHECK(v.components(VboModel::kColor) == 4);
  v.attribute(VboModel::kColor, 3, true, &keeps);                // glColor3f: writes 3, alpha kept
  CHECK(keeps);
}
