// The fast float-mode kernel: the same operations as the generic float path (equation.cpp
// light_vertex_float), eight vertices at a time in AVX2 registers, specialised on the
// LightingKey (templates over the vertex-level shape, uniform branches per light over each batch
// of eight), and spread over threads for large batches. It is bit-identical to the generic path
// (a test proves it on the corpus and on random states); the generic path stays the oracle and
// the fallback for what the kernel does not cover.
#pragma once

#include <span>

#include "fixedlight/lighting/equation.h"

namespace fl::lighting::fast {

// Whether the kernel covers this state on this CPU: AVX2 and FMA, lighting on, no per-vertex
// materials, no colour material, no variations or peer deviations.
bool covers(const DerivedLighting<float>& d);

// Lights `in` into `out` (same sizes). Uses up to `threads` threads (0: one per core) when the
// batch is large; the result does not depend on the thread count.
void light(const DerivedLighting<float>& d, std::span<const LightingInput<float>> in,
           std::span<LitColor<float>> out, unsigned threads = 0);

}  // namespace fl::lighting::fast
