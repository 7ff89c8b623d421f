// The vertex diff's alignment of the two feedback streams around slivers: triangles whose winding
// is below float resolution, which one side may cull and the other keep.
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "fixedlight/conformance/vertex_diff.h"

namespace fc = fl::conformance;
using fl::raster::FeedbackItem;
using fl::raster::FeedbackToken;

namespace {

template <class T>
FeedbackItem<T> triangle(double ax, double ay, double bx, double by, double cx, double cy) {
  FeedbackItem<T> t;
  t.token = FeedbackToken::Polygon;
  t.count = 3;
  t.first_of_triangle = true;
  const double xy[3][2] = {{ax, ay}, {bx, by}, {cx, cy}};
  for (int k = 0; k < 3; ++k) {
    t.v[k].window = {T(xy[k][0]), T(xy[k][1]), T(0.5)};
    t.v[k].color = {T(1), T(1), T(1), T(1)};
    t.v[k].source = k;  // an original vertex (-1 would be one made by clipping)
  }
  return t;
}

// Two vertices 1e-6 pixel apart at (40, 30), the third 5 pixels away: its winding is below float
// resolution there (two float ulps of 40 are 1e-5).
template <class T>
FeedbackItem<T> sliver() {
  return triangle<T>(40.0, 30.0, 45.0, 33.0, 40.000001, 30.0);
}

template <class T>
std::vector<FeedbackItem<T>> stream(bool with_sliver) {
  std::vector<FeedbackItem<T>> s{triangle<T>(1, 1, 10, 1, 1, 10)};
  if (with_sliver) s.push_back(sliver<T>());
  s.push_back(triangle<T>(20, 20, 30, 20, 20, 30));
  return s;
}

bool all_in_slivers(const fc::VertexDiff& d) {
  return std::all_of(d.outside.begin(), d.outside.end(), [](const fc::VertexDiff::Outside& o) { return o.facing_rounding; });
}

}  // namespace

TEST_CASE("vertex diff: a sliver kept on one side only leaves the streams in step", "[conformance][diff]") {
  const auto reference_without = stream<float>(false), reference_with = stream<float>(true);
  // The float mode keeps a sliver the reference culled, and the other way round.
  const fc::VertexDiff kept = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Llvmpipe, stream<float>(true), reference_without);
  CHECK(kept.structure_ok);
  CHECK(kept.out_of_tolerance == 3);
  CHECK(all_in_slivers(kept));
  const fc::VertexDiff culled = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Llvmpipe, stream<float>(false), reference_with);
  CHECK(culled.structure_ok);
  CHECK(culled.out_of_tolerance == 3);
  CHECK(all_in_slivers(culled));
  // The spec mode's own word decides its side: a sliver it did not call ambiguous is a triangle.
  auto spec = stream<double>(true);
  const fc::VertexDiff unmarked = fc::diff_vertices(fl::Arithmetic::Spec, fc::Driver::Softpipe, spec, reference_without);
  CHECK_FALSE(unmarked.structure_ok);
  spec[1].winding_ambiguous = true;
  const fc::VertexDiff marked = fc::diff_vertices(fl::Arithmetic::Spec, fc::Driver::Softpipe, spec, reference_without);
  CHECK(marked.structure_ok);
  CHECK(all_in_slivers(marked));
}

TEST_CASE("vertex diff: an extra triangle that is no sliver is a structure difference", "[conformance][diff]") {
  auto engine = stream<float>(false);
  engine.insert(engine.begin() + 1, triangle<float>(5, 5, 15, 5, 5, 15));  // a real area
  const fc::VertexDiff d = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Llvmpipe, engine, stream<float>(false));
  CHECK_FALSE(d.structure_ok);
  // Two different slivers at the same place: paired, their vertices in slivers.
  auto a = stream<float>(true), b = stream<float>(true);
  b[1] = triangle<float>(40.0, 30.0, 35.0, 34.0, 40.000001, 30.0);
  const fc::VertexDiff swapped = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Llvmpipe, a, b);
  CHECK(swapped.structure_ok);
  CHECK(swapped.out_of_tolerance > 0);
  CHECK(all_in_slivers(swapped));
}

TEST_CASE("vertex diff: a clipped triangle may start at another vertex, an unclipped one may not", "[conformance][diff]") {
  std::vector<FeedbackItem<float>> engine{triangle<float>(1, 1, 10, 1, 1, 10)};
  std::vector<FeedbackItem<float>> reference{triangle<float>(1, 10, 1, 1, 10, 1)};  // the same, begun at the third
  const fc::VertexDiff unclipped = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Softpipe, engine, reference);
  CHECK(unclipped.out_of_tolerance == 3);
  CHECK(unclipped.clip_rotations == 0);
  reference[0].v[0].source = -1;  // made by the clipper
  const fc::VertexDiff clipped = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Softpipe, engine, reference);
  CHECK(clipped.pass());
  CHECK(clipped.clip_rotations == 1);
}

namespace {

// The three points (GL_POINT) or lines (GL_LINE, the unfilled stage's order v2-v0, v0-v1, v1-v2)
// of a triangle drawn in a polygon mode, tagged as one sliver on the engine's side.
template <class T>
std::vector<FeedbackItem<T>> unfilled(const FeedbackItem<T>& t, FeedbackToken token, uint32_t sliver_id) {
  std::vector<FeedbackItem<T>> out;
  const int order[3][2] = {{2, 0}, {0, 1}, {1, 2}};
  for (int k = 0; k < 3; ++k) {
    FeedbackItem<T> p;
    p.token = token;
    p.sliver = sliver_id;
    p.first_of_triangle = k == 0;
    if (token == FeedbackToken::Point) {
      p.count = 1;
      p.v[0] = t.v[k];
    } else {
      p.count = 2;
      p.v[0] = t.v[order[k][0]];
      p.v[1] = t.v[order[k][1]];
    }
    out.push_back(p);
  }
  return out;
}

template <class T>
std::vector<FeedbackItem<T>> stream_with(const std::vector<FeedbackItem<T>>& middle) {
  std::vector<FeedbackItem<T>> s{triangle<T>(1, 1, 10, 1, 1, 10)};
  s.insert(s.end(), middle.begin(), middle.end());
  s.push_back(triangle<T>(20, 20, 30, 20, 20, 30));
  s.push_back(triangle<T>(50, 20, 60, 20, 50, 30));
  return s;
}

}  // namespace

TEST_CASE("vertex diff: a sliver drawn in a polygon mode pairs as one group whatever mode each side chose",
          "[conformance][diff]") {
  const auto poly = sliver<float>();
  const auto points = unfilled(poly, FeedbackToken::Point, 1);
  const auto lines = unfilled(poly, FeedbackToken::Line, 1);
  // The engine's points against the reference's filled polygon, and the other way round (random
  // seed 2698: a cone's apex under glPolygonMode(GL_BACK, GL_POINT)).
  for (const auto& [engine, reference] :
       {std::pair{stream_with(points), stream_with<float>({poly})}, std::pair{stream_with<float>({poly}), stream_with(points)},
        std::pair{stream_with(lines), stream_with(points)}, std::pair{stream_with(lines), stream_with<float>({})},
        std::pair{stream_with<float>({}), stream_with(lines)}}) {
    const fc::VertexDiff d = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Llvmpipe, engine, reference);
    INFO(d.structure_message);
    CHECK(d.structure_ok);
    CHECK(d.out_of_tolerance > 0);
    CHECK(all_in_slivers(d));
    CHECK(d.vertices >= 9);  // the three real triangles are compared
  }
  // Two neighbouring pole slivers kept one each side (random seed 2388: the teapot's pole in
  // GL_LINE mode): both groups unpaired, the streams in step after them.
  const auto other = triangle<float>(40.0, 30.0, 35.0, 34.0, 40.000001, 30.0);
  auto engine = stream_with(lines);
  auto reference = stream_with(unfilled(other, FeedbackToken::Line, 0));
  const fc::VertexDiff swapped = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Llvmpipe, engine, reference);
  CHECK(swapped.structure_ok);
  CHECK(all_in_slivers(swapped));
  // A sliver only the reference drew, whose first two points are where the next triangle's are
  // (random seed 2582, a teapot's pole): checked whole, not paired point by point.
  const auto next = triangle<float>(40.0, 30.0, 45.0, 33.0, 41.0, 35.0);
  auto only_reference = unfilled(poly, FeedbackToken::Point, 0);
  for (auto& t : only_reference) t.v[0].color = {0.5f, 0.5f, 0.5f, 1.0f};  // the other face's colour
  const auto next_points = unfilled(next, FeedbackToken::Point, 0);
  only_reference.insert(only_reference.end(), next_points.begin(), next_points.end());
  const fc::VertexDiff shared = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Llvmpipe, stream_with(next_points),
                                                  stream_with(only_reference));
  CHECK(shared.structure_ok);
  CHECK(shared.out_of_tolerance == 3);
  CHECK(all_in_slivers(shared));
  // Points of a triangle with a real area are no sliver: the streams part.
  const auto real = triangle<float>(5, 5, 15, 5, 5, 15);
  const fc::VertexDiff parted = fc::diff_vertices(fl::Arithmetic::Float, fc::Driver::Llvmpipe,
                                                  stream_with(unfilled(real, FeedbackToken::Point, 0)),
                                                  stream_with<float>({real}));
  CHECK_FALSE(parted.structure_ok);
}
