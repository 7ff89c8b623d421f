// fixedlight bench on a small scene, every mode once: the figures are there and consistent (no
// timing is asserted: the machine is noisy; the figures are printed by `fixedlight bench`).
#include <catch2/catch.hpp>

#include "fixedlight/conformance/bench.h"

namespace fc = fl::conformance;

TEST_CASE("bench: every mode measured, errors against the spec mode", "[conformance][bench]") {
  fc::BenchOptions o;
  o.repeats = 2;
  const fc::SceneBench b = fc::bench_scene(std::string(FL_CORPUS_DIR) + "/lecture_material.scn", o);
  CHECK(b.name == "lecture_material");
  CHECK(b.lit_vertices_per_frame > 1000);
  REQUIRE(b.modes.size() == 5);
  const fc::ModeResult* float_mode = nullptr;
  const fc::ModeResult* fast_mode = nullptr;
  for (const fc::ModeResult& r : b.modes) {
    INFO(fc::bench_mode_name(r.mode) << ": " << r.message);
    REQUIRE(r.ok);
    CHECK(r.frame_seconds.size() == 2 * b.frames);
    CHECK(r.min <= r.median);
    CHECK(r.median <= r.max);
    CHECK(r.lit_vertices_per_second > 0.0);
    CHECK(r.vertex_error_measured);
    CHECK(r.pixel_error_measured);
    if (r.mode == fc::BenchMode::Spec) CHECK(r.vertex_max_abs == 0.0);
    else CHECK(r.vertex_max_abs < 1e-4);  // float rounding, not a different equation
    CHECK(r.pixel_max_lsb <= 1);
    if (r.mode == fc::BenchMode::Float) float_mode = &r;
    if (r.mode == fc::BenchMode::Fast) fast_mode = &r;
  }
  REQUIRE(float_mode);
  REQUIRE(fast_mode);
  // The fast kernel is bit-identical to the generic path: the same errors to the last bit.
  CHECK(fast_mode->vertex_max_abs == float_mode->vertex_max_abs);
  CHECK(fast_mode->vertex_mean_abs == float_mode->vertex_mean_abs);

  const std::string svg = fc::bench_svg({b});
  CHECK_THAT(svg, Catch::StartsWith("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  CHECK_THAT(svg, Catch::Contains("lecture_material"));
  CHECK_THAT(svg, Catch::Contains("osmesa-llvmpipe"));
  const auto j = fc::bench_json({b});
  CHECK(j.at(0).at("modes").size() == 5);
  CHECK(j.at(0).at("modes").at(2).at("mode") == "fast");
  CHECK(j.at(0).at("modes").at(2).contains("median_seconds"));
}
