// The vbo model's flush decisions, call by call, against what Mesa 22.3's vbo_exec_api.c does.
#include <catch2/catch.hpp>

#include "fixedlight/conformance/vbo_model.h"

using fl::conformance::VboModel;

namespace {

// glBegin; n x (glColor3f, glVertex3f); glEnd. Returns whether anything flushed on the way.
bool primitive(VboModel& v, int vertices) {
  bool flushed = v.begin();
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
  CHECK(v.unmodelled_splits() == 0);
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
  CHECK_FALSE(v.begin());                                // flushes nothing, but resets the format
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

TEST_CASE("vbo: an upgrade in the middle of a primitive is counted as not modelled", "[conformance][vbo]") {
  VboModel v;
  v.begin();
  v.attribute(VboModel::kPosition, 3, true);
  v.vertex();
  CHECK(v.attribute(VboModel::kNormal, 3, true));
  CHECK(v.unmodelled_splits() == 1);
  v.attribute(VboModel::kPosition, 4, true);
  CHECK(v.unmodelled_splits() == 2);
}

TEST_CASE("vbo: the active size follows a shrink but not a regrowth within the stored size", "[conformance][vbo]") {
  VboModel v;
  bool keeps = true;
  v.begin();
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
