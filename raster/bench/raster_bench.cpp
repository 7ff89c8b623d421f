// Rasterizer micro-benchmarks (Google Benchmark): the cost of filling pixels, without lighting.
// A smooth, depth-tested pair of triangles covering a W x W window, W from 128 to 2048: the time
// per frame against the covered pixels gives the fill cost's exponent (1 when linear).
// Run: build/bin/fl_raster_bench  (figures per run; nothing here asserts a time).
#include <benchmark/benchmark.h>

#include <GL/gl.h>

#include "fixedlight/raster/rasterizer.h"

using namespace fl;
using namespace fl::raster;

namespace {

void BM_FillWindow(benchmark::State& st) {
  const int w = static_cast<int>(st.range(0));
  Rasterizer<Arithmetic::Float> r(w, w, true);
  ProcessedDraw<Arithmetic::Float> d;
  d.mode = GL_TRIANGLES;
  d.raster.viewport[2] = d.raster.viewport[3] = w;
  d.raster.depth_test = true;
  d.raster.depth_func = GL_LEQUAL;
  const Vec4f corners[4] = {{-1, -1, 0.2f, 1}, {1, -1, 0.4f, 1}, {1, 1, 0.6f, 1}, {-1, 1, 0.3f, 1}};
  const int order[6] = {0, 1, 2, 0, 2, 3};
  for (int k = 0; k < 6; ++k) {
    d.clip.push_back(corners[order[k]]);
    lighting::LitColor<float> c;
    c.primary[0] = c.primary[1] = {0.2f * order[k], 0.5f, 1.0f - 0.2f * order[k], 1.0f};
    c.secondary[0] = c.secondary[1] = {0, 0, 0, 1};
    d.lit.push_back(c);
    d.stream_index.push_back(uint64_t(k));
  }
  ClearRequest clear;
  clear.color = clear.depth = true;
  for (auto _ : st) {
    r.clear(clear, d.raster);
    r.draw(d, DrawPath::Arrays);
    benchmark::DoNotOptimize(r.framebuffer().rgba8.data());
  }
  st.counters["pixels_per_s"] = benchmark::Counter(double(w) * w * double(st.iterations()), benchmark::Counter::kIsRate);
  st.SetComplexityN(int64_t(w) * w);
}

}  // namespace

BENCHMARK(BM_FillWindow)->RangeMultiplier(2)->Range(128, 2048)->UseRealTime()->Complexity(benchmark::oN);
BENCHMARK_MAIN();
