// A model of Mesa's immediate-mode vertex buffer (src/mesa/vbo/vbo_exec_api.c, Mesa 22.3), as far
// as it decides which glBegin/glEnd primitives reach the driver together.
//
// Why it matters: vbo concatenates consecutive primitives of the same independent mode into one
// draw (try_vbo_merge) unless it flushed in between, and llvmpipe decides per draw batch how to
// split quads and whether to run the clipper (raster/rasterizer.cpp). GL itself does not care:
// the pixels of a conforming implementation may not depend on it, so this is the reference's
// behaviour, reproduced so that pixels can be compared exactly.
//
// What flushes the stored primitives (draws them):
//  * a state change outside glBegin/glEnd once vertices are stored (FLUSH_VERTICES); it also
//    resets the vertex format. Setters that find the state unchanged return before it.
//  * an attribute call that grows the vertex format (vbo_exec_fixup_vertex ->
//    vbo_exec_wrap_upgrade_vertex): an attribute not stored per vertex yet, or with more
//    components than stored so far. Outside glBegin/glEnd, an attribute new to a buffer holding
//    more than 8 vertices resets the format first.
//  * glBegin when the format holds attributes but no position (attributes isolated from the
//    primitives before them).
//  * an upgrade in the middle of a primitive (vbo_exec_wrap_buffers): the section so far is drawn
//    as a primitive of its own and the primitive goes on from copies of some of its vertices
//    (vbo_copy_vertices). GL sees one primitive, so this is known reference defect
//    vbo-wrap-splits-primitive: the model says where and how (wrap()), the engine splits only
//    with its variation.
// Not modelled: the buffer filling up, which wraps the same way (only immediate-mode streams of
// more than about 10,000 vertices reach it).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "fixedlight/raster/machine.h"

namespace fl::conformance {

class VboModel {
 public:
  // The attributes vbo stores per vertex (VBO_ATTRIB_*), materials by face and property.
  enum Attribute : uint8_t {
    kPosition,
    kNormal,
    kColor,
    kTexCoord,  // texture unit 0: not modelled, but its attribute shapes vbo's vertex format
    kMaterial,  // + 6 * face (0 front, 1 back) + property (emission, ambient, diffuse, specular, shininess, indexes)
    kAttributes = kMaterial + 12,
  };
  static constexpr Attribute material(int face, int property) {
    return static_cast<Attribute>(kMaterial + 6 * face + property);
  }

  // An attribute call of `components` floats. Returns true when vbo flushes the stored
  // primitives first. `*keeps_stored_tail` (when given) tells whether the components past
  // `components` keep what the buffer's current vertex held instead of GL's defaults: vbo writes
  // only `components` values when the attribute's active size already equals it, and the active
  // size follows a shrink but not a regrowth within the stored size (vbo_exec_fixup_vertex), so
  // after glColor4f, glColor3f, glColor4f a further glColor3f keeps the last alpha.
  bool attribute(Attribute a, int components, bool inside_begin_end, bool* keeps_stored_tail = nullptr);
  // glBegin(mode); true when it flushes first.
  bool begin(uint32_t mode);
  // glVertex inside glBegin/glEnd (after attribute(kPosition, ...)).
  void vertex() {
    ++stored_;
    ++in_primitive_;
  }
  // glEnd: a primitive with vertices asks for a flush at the next state change.
  void end() {
    if (in_primitive_) needs_flush_ = true;
    in_primitive_ = 0;
  }
  // A state change or a draw call outside glBegin/glEnd (FLUSH_VERTICES, FLUSH_FOR_DRAW); true
  // when it flushes.
  bool state_change();
  // Whether the next state change flushes (NeedFlush & FLUSH_STORED_VERTICES), and setting it as
  // a FLUSH_CURRENT does (vbo_exec_FlushVertices_internal leaves NeedFlush = ~FLUSH_UPDATE_CURRENT).
  bool needs_flush() const { return needs_flush_; }
  void set_needs_flush() { needs_flush_ = true; }
  // Whether glBegin now would flush and reset the vertex format (attributes set, no position).
  bool begin_resets() const { return any_attribute() && size_[kPosition] == 0; }

  int components(Attribute a) const { return size_[a]; }
  int active_components(Attribute a) const { return active_[a]; }
  // The split the last attribute() call made in the open primitive, if it made one (taken once).
  std::optional<raster::PrimitiveWrap> take_wrap() {
    auto w = wrap_;
    wrap_.reset();
    return w;
  }
  uint32_t wraps() const { return wraps_; }  // splits so far

 private:
  bool any_attribute() const;
  void reset_format() {
    size_.fill(0);
    active_.fill(0);
  }

  std::array<uint8_t, kAttributes> size_{};    // components stored per vertex (0: not stored)
  std::array<uint8_t, kAttributes> active_{};  // components the last call wrote (active_size)
  uint32_t stored_ = 0;                      // vertices in the buffer since its last flush
  uint32_t in_primitive_ = 0;                // vertices of the open primitive's section
  uint32_t mode_ = 0;                        // the open primitive's mode
  bool section_begins_ = true;               // markers[].begin of the open section
  bool needs_flush_ = false;                 // FLUSH_STORED_VERTICES in ctx->Driver.NeedFlush
  std::optional<raster::PrimitiveWrap> wrap_;
  uint32_t wraps_ = 0;
};

// How vbo splits an open primitive of `mode` whose section holds `count` vertices (count > 0),
// with `stored` vertices in the buffer in all (Mesa 22.3 vbo_exec_wrap_buffers, vbo_copy_vertices).
raster::PrimitiveWrap vbo_wrap(uint32_t mode, uint32_t count, bool section_begins, uint32_t stored);

}  // namespace fl::conformance
