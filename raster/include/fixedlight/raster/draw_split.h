// How llvmpipe's draw module splits a long draw into segments (Mesa 22.3 draw_pt_vsplit.c through
// draw_split_tmp.h), which the engine follows: each segment decides on its own whether it goes
// through the primitive pipeline (when any vertex it fetches is clipped) or straight to
// llvmpipe's setup (lp_setup_vbuf.c), and the two treat some primitives differently (a smooth
// quad's diagonal, a quad strip's triangle order, the float cull, the nine-vertex list). The
// segments' primitives together are exactly the unsplit draw's (GL 2.1 2.6.1): strips overlap
// by their shared vertices at even steps, so no triangle changes its winding; later pieces of a
// fan or polygon start from the draw's first vertex; a split line loop becomes line strips, the
// last closed back to the first vertex; the split flags keep a line strip's stipple running and
// drop a polygon's internal edges.
//
// Streaming cuts long draws into chunks of whole segments, so a chunk's segments are the draw's.
#pragma once

#include <cstdint>
#include <vector>

#include "fixedlight/raster/raster_constants.h"

namespace fl::raster {

// How a draw reached the pipeline: it decides llvmpipe's quad split and whether its triangle-list
// analysis runs (lp_setup_vbuf.c: for non-indexed draws only), and how the draw is split.
enum class DrawPath : uint8_t { Immediate, Arrays, Elements };

// One segment: primitives of `mode` over the vertex positions vertex(0..vertices()).
struct Segment {
  uint32_t mode = 0;         // its primitive type: a split line loop's pieces are line strips
  uint32_t start = 0;        // position of its first vertex in the draw's vertex list
  uint32_t count = 0;        // vertices from `start`
  bool spoke = false;        // a later piece of a split fan or polygon: position 0 replaces `start`
  bool close = false;        // the last piece of a split line loop: position 0 appended
  bool before = false;       // DRAW_SPLIT_BEFORE: a piece precedes it
  bool after = false;        // DRAW_SPLIT_AFTER: a piece follows it
  DrawPath path = DrawPath::Arrays;  // how llvmpipe's setup receives it (re-indexed pieces: Elements)

  uint32_t vertices() const { return count + (close ? 1 : 0); }
  uint32_t vertex(uint32_t i) const { return (spoke && i == 0) || (close && i == count) ? 0 : start + i; }
};

// The segments of a draw of `count` vertices (none when it has no whole primitive).
// - Arrays (and independent primitives from glBegin/glEnd): one segment up to 4096 vertices
//   (the llvm middle end's max_vertices); beyond, pieces of 4096 (trimmed to whole primitives),
//   1024 for fans and polygons, 1023 for line loops.
// - Elements: one segment up to `elements_limit` (elements_piece_limit), pieces of 1024 (1023
//   for triangles and line loops) beyond.
// - Immediate strips, fans, loops and polygons: one segment (vbo_exec's own buffer wrapping is
//   not modelled).
// `indexed_loop_pieces`: known reference defect llvmpipe-split-indexed-loop-chords (GL 2.1 2.6.1
// wants one closed loop): Mesa's indexed splitter (vsplit_segment_loop_<type>) does not mark an
// indexed loop's pieces to be drawn as strips, so they stay GL_LINE_LOOP, and llvmpipe's setup
// closes each piece it draws with a chord from its last vertex to its first. Off normally.
std::vector<Segment> split_draw(uint32_t mode, uint32_t count, DrawPath path, bool indexed_loop_pieces = false,
                                uint32_t elements_limit = kPieceVertices);

// The most indices llvmpipe's draw module takes as one piece of an indexed draw: 4096 when
// vsplit_primitive's direct path applies (draw_pt_vsplit_tmp.h: 16-bit indices from 0 whose range
// [min, max] is no wider than the draw; the bounds are known, as Mesa computes them for client
// arrays), else vsplit's SEGMENT_SIZE, 1024. (The direct path fetches every vertex of the range,
// so an unreferenced clipped vertex inside it would send the draw to the clipper: not modelled.)
uint32_t elements_piece_limit(uint32_t index_size, uint32_t min_index, uint32_t max_index, uint32_t count);

// draw_pt_split_prim: the vertices of a mode's first primitive and those each next one adds
// (points 1/1, lines 2/2, strips and loops 2/1, triangles 3/3, triangle strips, fans and
// polygons 3/1, quads 4/4, quad strips 4/2); {0, 0} for an unknown mode.
struct PrimitiveShape {
  uint32_t first = 0, incr = 0;
};
PrimitiveShape primitive_shape(uint32_t mode);

// draw_pt_trim_count: the vertices that make whole primitives.
uint32_t whole_primitive_vertices(uint32_t mode, uint32_t count);

}  // namespace fl::raster
