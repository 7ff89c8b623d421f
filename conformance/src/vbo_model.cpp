// Mesa 22.3 vbo_exec_api.c: vbo_exec_fixup_vertex, vbo_exec_wrap_upgrade_vertex, _mesa_Begin,
// vbo_exec_FlushVertices_internal.
#include "fixedlight/conformance/vbo_model.h"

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
  if (inside_begin_end && in_primitive_ > 0) ++unmodelled_splits_;
  // Outside glBegin/glEnd, an attribute new to a buffer of more than 8 vertices starts a fresh
  // format, so it does not bloat the vertices that follow.
  if (!inside_begin_end && !old_size && last_count > 8 && any_attribute()) reset_format();
  size_[a] = n;
  active_[a] = n;
  stored_ = 0;
  return last_count > 0;
}

bool VboModel::begin() {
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

}  // namespace fl::conformance
