// Mesa 22.3 vbo_exec_api.c: vbo_exec_fixup_vertex, vbo_exec_wrap_upgrade_vertex, _mesa_Begin,
// vbo_exec_FlushVertices_internal, vbo_exec_wrap_buffers, _mesa_End; vbo_exec.c: vbo_copy_vertices.
#include "fixedlight/conformance/vbo_model.h"

#include <GL/gl.h>

#include <algorithm>

namespace fl::conformance {

bool VboModel::any_attribute() const {
  return std::any_of(size_.begin(), size_.end(), [](uint8_t s) { return s != 0; });
}

bool VboModel::attribute(Attribute a, int components, bool inside_begin_end, bool* keeps_stored_tail) {
  const auto n = static_cast<uint8_t>(components);
  // Only a shrink below the active size resets the components past n; otherwise vbo writes n.
  if (keeps_stored_tail) *keeps_stored_tail = n < size_[a] && n >= active_[a];
  if (active_[a] == n) return false;
  if (n < active_[a]) {  // smaller: the components past n get their defaults; no flush
    active_[a] = n;
    return false;
  }
  if (n <= size_[a]) return false;  // larger than active but within the stored size: nothing
  // Larger than stored: flush and grow the format (vbo_exec_wrap_upgrade_vertex).
  const uint32_t last_count = stored_;
  const bool old_size = size_[a] != 0;
  const bool splits = inside_begin_end && in_primitive_ > 0;
  if (splits) {
    wrap_ = vbo_wrap(mode_, in_primitive_, section_begins_, stored_);
    wrap_->color_in_format = size_[kColor] > 0;  // the section's vertices, before this upgrade
    ++wraps_;
  }
  // Outside glBegin/glEnd, an attribute new to a buffer of more than 8 vertices starts a fresh
  // format, so it does not bloat the vertices that follow.
  if (!inside_begin_end && !old_size && last_count > 8 && any_attribute()) reset_format();
  size_[a] = n;
  active_[a] = n;
  stored_ = 0;
  if (splits) {  // the copies start the buffer again
    stored_ = in_primitive_ = wrap_->copies;
    section_begins_ = wrap_->next_begins;
  }
  return last_count > 0;
}

bool VboModel::begin(uint32_t mode) {
  mode_ = mode;
  section_begins_ = true;
  wrap_.reset();
  if (!(any_attribute() && size_[kPosition] == 0)) return false;
  const bool drew = stored_ > 0;
  stored_ = 0;
  reset_format();
  needs_flush_ = false;
  return drew;
}

bool VboModel::state_change() {
  if (!needs_flush_) return false;
  const bool drew = stored_ > 0;
  stored_ = 0;
  reset_format();
  needs_flush_ = false;
  return drew;
}

raster::PrimitiveWrap vbo_wrap(uint32_t mode, uint32_t count, bool section_begins, uint32_t stored) {
  raster::PrimitiveWrap w;
  w.mode = mode;
  w.count = count;
  // vbo_exec_wrap_buffers: a loop's section is drawn as a strip; a later section leaves out the
  // loop's first vertex, which its copies began with, for the last section to close onto.
  if (mode == GL_LINE_LOOP) {
    w.mode = GL_LINE_STRIP;
    if (!section_begins) {
      w.first = 1;
      w.count = count - 1;
    }
  }
  auto copy_last = [&](uint32_t n) {
    for (uint32_t i = 0; i < n; ++i) w.copied[i] = count - n + i;
    w.copies = n;
  };
  // vbo_copy_vertices, by the primitive's own mode.
  switch (mode) {
    case GL_POINTS: break;
    case GL_LINES: copy_last(count % 2); break;
    case GL_TRIANGLES: copy_last(count % 3); break;
    case GL_QUADS: copy_last(count % 4); break;
    case GL_LINE_STRIP: copy_last(std::min(1u, count)); break;
    case GL_LINE_LOOP:
    case GL_TRIANGLE_FAN:
    case GL_POLYGON: {
      // The first vertex and the last one drawn. For a loop's later section Mesa steps back to
      // the first vertex but counts from the shortened section, so it copies the one before the
      // last (a second split of one loop draws a line from the wrong vertex; reproduced as is).
      const uint32_t n = w.count;
      if (n >= 1) w.copied[w.copies++] = 0;
      if (n >= 2) w.copied[w.copies++] = n - 1;
      break;
    }
    case GL_TRIANGLE_STRIP:
      w.count -= count % 2;  // an even number of triangles keeps the facing of the rest
      [[fallthrough]];
    case GL_QUAD_STRIP: copy_last(count <= 1 ? count : 2 + count % 2); break;
    default: break;
  }
  w.draws = w.copies != stored;  // vbo_exec_vtx_flush draws unless it would only copy
  w.next_begins = section_begins && w.copies == count;
  return w;
}

}  // namespace fl::conformance
