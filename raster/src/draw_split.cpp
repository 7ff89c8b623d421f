// draw_split.h: llvmpipe's segments of a draw.
#include "fixedlight/raster/draw_split.h"

#include <GL/gl.h>

#include <algorithm>

#include "fixedlight/raster/raster_constants.h"

namespace fl::raster {

static_assert(independent_primitive_vertices(GL_POINTS) == 1 && independent_primitive_vertices(GL_LINES) == 2 &&
              independent_primitive_vertices(GL_TRIANGLES) == 3 && independent_primitive_vertices(GL_QUADS) == 4 &&
              independent_primitive_vertices(GL_TRIANGLE_STRIP) == 0);  // raster_constants.h spells the enums

PrimitiveShape primitive_shape(uint32_t mode) {
  switch (mode) {
    case GL_POINTS: return {1, 1};
    case GL_LINES: return {2, 2};
    case GL_LINE_STRIP:
    case GL_LINE_LOOP: return {2, 1};
    case GL_TRIANGLES: return {3, 3};
    case GL_TRIANGLE_STRIP:
    case GL_TRIANGLE_FAN:
    case GL_POLYGON: return {3, 1};
    case GL_QUADS: return {4, 4};
    case GL_QUAD_STRIP: return {4, 2};
    default: return {0, 0};
  }
}

uint32_t whole_primitive_vertices(uint32_t mode, uint32_t count) {
  const PrimitiveShape s = primitive_shape(mode);
  if (s.incr == 0 || count < s.first) return 0;
  return count - (count - s.first) % s.incr;
}


uint32_t elements_piece_limit(uint32_t index_size, uint32_t min_index, uint32_t max_index, uint32_t count) {
  const bool direct = index_size == 2 && min_index == 0 && count > 0 && max_index - min_index <= count - 1;
  return direct ? kPieceVertices : kSegmentVertices;
}

std::vector<Segment> split_draw(uint32_t mode, uint32_t count, DrawPath path, bool indexed_loop_pieces,
                                uint32_t elements_limit) {
  count = whole_primitive_vertices(mode, count);
  if (count == 0) return {};
  const bool fan = mode == GL_TRIANGLE_FAN || mode == GL_POLYGON;
  const bool loop = mode == GL_LINE_LOOP;
  const bool shared = independent_primitive_vertices(mode) == 0;
  const uint32_t one_piece = path == DrawPath::Elements ? std::min(elements_limit, kPieceVertices) : kPieceVertices;
  if (count <= one_piece || (path == DrawPath::Immediate && shared)) return {Segment{mode, 0, count, false, false, false, false, path}};
  // draw_split_tmp.h: pieces of `most` vertices, each next one starting `rollback` vertices
  // before the end of the last (the vertices its first primitive shares with the one before).
  uint32_t most = kPieceVertices;
  if (path == DrawPath::Elements) most = loop ? kSegmentVertices - 1 : kSegmentVertices;
  else if (fan) most = kSegmentVertices;
  else if (loop) most = kSegmentVertices - 1;
  const PrimitiveShape s = primitive_shape(mode);
  uint32_t piece = whole_primitive_vertices(mode, std::min(most, count));
  // "Flush an even number of triangles": never needed with these sizes, kept for the rule's sake.
  if (mode == GL_TRIANGLE_STRIP && piece < count && !(((piece - s.first) / s.incr) & 1)) piece -= s.incr;
  const uint32_t rollback = s.first - s.incr;
  std::vector<Segment> out;
  for (uint32_t begin = 0;;) {
    Segment g;
    g.mode = loop && !(indexed_loop_pieces && path == DrawPath::Elements) ? GL_LINE_STRIP : mode;  // DRAW_LINE_LOOP_AS_STRIP
    g.start = begin;
    g.before = begin != 0;
    g.after = count - begin > piece;
    g.count = g.after ? piece : count - begin;
    g.spoke = fan && g.before;              // vsplit_segment_fan: the draw's first vertex, re-indexed
    g.close = loop && g.before && !g.after;  // vsplit_segment_loop closes only the last piece
    g.path = (g.spoke || g.close) ? DrawPath::Elements : path;  // re-indexed pieces reach setup indexed
    out.push_back(g);
    if (!g.after) break;
    begin += piece - rollback;
  }
  return out;
}

}  // namespace fl::raster
