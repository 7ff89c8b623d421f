// One scene through both backends, diffed.
#include "fixedlight/conformance/compare.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <ostream>
#include <fstream>
#include <sstream>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "fixedlight/conformance/engine_backend.h"
#include "fixedlight/conformance/image_io.h"
#include "fixedlight/lighting/spec_conditions.h"
#include "fixedlight/scenes/parser.h"

namespace fl::conformance {

std::string_view verdict_name(Verdict v) {
  switch (v) {
    case Verdict::Pass: return "pass";
    case Verdict::Fail: return "fail";
    case Verdict::KnownDefect: return "known reference defect";
    case Verdict::Error: return "error";
  }
  return "?";
}

std::string report_folder_name(const SceneComparison& c) {
  if (!c.report_name.empty()) return fmt::format("{}.{}", c.report_name, driver_name(c.driver));
  // prog.c and prog.trace keep their extensions, so that they do not share a folder.
  const std::filesystem::path name(c.scene_name);
  return fmt::format("{}.{}", name.extension() == ".scn" ? name.stem().string() : name.string(),
                     driver_name(c.driver));
}

ComparisonFigures figures(const SceneComparison& c) {
  ComparisonFigures f;
  const VertexDiff& d = c.float_diff;
  f.vertices = d.vertices;
  for (int q : {kR, kG, kB, kA}) {
    f.max_vertex_error = std::max(f.max_vertex_error, d.stats[q].max_abs);
    f.max_vertex_ulps = std::max(f.max_vertex_ulps, d.stats[q].max_ulps);
  }
  for (const PixelDiff& p : c.pixels) {
    if (!p.comparable()) continue;
    f.pixels += p.pixels;
    f.identical_pixels += p.identical;
    f.max_lsb = std::max(f.max_lsb, p.max_lsb());
  }
  return f;
}

namespace {

// The feedback stream without the draws of the given [first, end) marker ranges: their tokens are
// dropped, their markers kept, so that both streams still line up.
template <class T>
std::vector<raster::FeedbackItem<T>> without_draws(const std::vector<raster::FeedbackItem<T>>& items,
                                                   const std::vector<std::pair<uint32_t, uint32_t>>& ranges) {
  if (ranges.empty()) return items;
  std::vector<raster::FeedbackItem<T>> out;
  out.reserve(items.size());
  bool dropping = false;
  for (const auto& item : items) {
    if (item.token == raster::FeedbackToken::PassThrough) {
      const uint32_t marker = raster::marked_draw(item.pass_through);
      dropping = std::any_of(ranges.begin(), ranges.end(),
                             [&](const auto& r) { return marker >= r.first && marker < r.second; });
      out.push_back(item);
    } else if (!dropping) {
      out.push_back(item);
    }
  }
  return out;
}

// GL errors are compared for the calls the engine models only.
std::vector<ErrorMismatch> modelled_only(const scenes::Scene& scene, std::vector<ErrorMismatch> mismatches) {
  std::erase_if(mismatches, [&](const ErrorMismatch& m) {
    return m.call < scene.calls.size() && !scenes::is_modelled(scene.calls[m.call]);
  });
  return mismatches;
}

void mark_not_comparable(std::vector<PixelDiff>& pixels, const std::vector<SceneComparison::NotComparable>& frames) {
  for (const SceneComparison::NotComparable& nc : frames)
    if (nc.frame < static_cast<int>(pixels.size())) pixels[nc.frame].not_comparable = nc.uses;
}

// The spec-mode draws with their lighting inputs, for lighting::spec_conditions: the spec run's
// own where it kept them, else a second spec run that keeps them (made once, when first needed).
class DrawInputs {
 public:
  DrawInputs(const scenes::Scene& scene, const EngineOptions& spec_options, const EngineRun<Arithmetic::Spec>& spec_run)
      : scene_(scene), options_(spec_options), run_(spec_run) {}

  // The conditions of each listed vertex (draw marker, stream index), 0 where it is not found.
  std::vector<uint32_t> conditions(const std::vector<VertexDiff::Outside>& outside) {
    const auto& draws = get();
    // Where each needed stream index was lit: the draw of the vertex's own marker where it is in
    // several (a vertex array's element drawn twice), else the first.
    std::unordered_map<int64_t, uint32_t> wanted_draw;
    for (const VertexDiff::Outside& o : outside)
      if (o.stream_index >= 0) wanted_draw.emplace(o.stream_index, o.draw);
    std::unordered_map<int64_t, std::pair<const raster::ProcessedDraw<Arithmetic::Spec>*, std::size_t>> where;
    std::unordered_map<uint32_t, const raster::DrawLightingInputs<Arithmetic::Spec>*> by_marker;  // first per draw
    for (const auto& d : draws) {
      if (!d.lighting_inputs) continue;
      if (!d.lighting_inputs->vertices.empty()) by_marker.try_emplace(d.draw_index, d.lighting_inputs.get());
      for (std::size_t i = 0; i < d.stream_index.size(); ++i) {
        const auto w = wanted_draw.find(static_cast<int64_t>(d.stream_index[i]));
        if (w == wanted_draw.end()) continue;
        auto [it, fresh] = where.try_emplace(w->first, &d, i);
        if (!fresh && d.draw_index == w->second) it->second = {&d, i};
      }
    }
    std::vector<uint32_t> out;
    out.reserve(outside.size());
    for (const VertexDiff::Outside& o : outside) {
      const auto it = where.find(o.stream_index);
      uint32_t cond = 0;
      if (it != where.end()) {
        const raster::DrawLightingInputs<Arithmetic::Spec>& in = *it->second.first->lighting_inputs;
        cond = lighting::spec_conditions(in.derived, in.materials, in.vertices[it->second.second]);
      } else if (const auto m = by_marker.find(o.draw); o.stream_index < 0 && m != by_marker.end()) {
        // A vertex made by clipping: only its draw's conditions (a per-vertex one cannot be known).
        const raster::DrawLightingInputs<Arithmetic::Spec>& in = *m->second;
        cond = lighting::spec_conditions(in.derived, in.materials, in.vertices.front()) &
               lighting::kTwoSidedPerVertexBackMaterial;
      }
      out.push_back(cond);
    }
    return out;
  }

  // Whether some draw's first vertex meets a draw-wide condition (kTwoSidedPerVertexBackMaterial).
  bool any_draw_has(uint32_t condition) {
    for (const auto& d : get()) {
      if (!d.lighting_inputs || d.lighting_inputs->vertices.empty()) continue;
      const raster::DrawLightingInputs<Arithmetic::Spec>& in = *d.lighting_inputs;
      if (lighting::spec_conditions(in.derived, in.materials, in.vertices.front()) & condition) return true;
    }
    return false;
  }

 private:
  const std::vector<raster::ProcessedDraw<Arithmetic::Spec>>& get() {
    const bool has_inputs = !run_.draws.empty() && std::all_of(run_.draws.begin(), run_.draws.end(),
                                                               [](const auto& d) { return d.lighting_inputs != nullptr; });
    if (has_inputs) return run_.draws;
    if (!kept_) {
      EngineOptions with = options_;
      with.keep_draws = true;
      with.keep_lighting_inputs = true;
      kept_ = run_engine<Arithmetic::Spec>(scene_, with);
    }
    return kept_->draws;
  }

  const scenes::Scene& scene_;
  const EngineOptions& options_;
  const EngineRun<Arithmetic::Spec>& run_;
  std::optional<EngineRun<Arithmetic::Spec>> kept_;
};

// The spec mode's vertices outside tolerance, classified by lighting::spec_conditions: those whose
// value GL leaves undefined are taken out of the count (the float mode still compares them bit for
// bit), and the range conditions of the rest are recorded for recognition by signature.
void classify_spec_outside(SceneComparison& c, DrawInputs& inputs) {
  const std::vector<uint32_t> conds = inputs.conditions(c.spec_diff.outside);
  constexpr uint32_t kRange = lighting::kNormalOutsideFloatRange | lighting::kLightDistanceOverflows;
  uint64_t undefined = 0;
  bool cover = true;
  uint32_t conditions = 0;
  for (std::size_t k = 0; k < conds.size(); ++k) {
    const uint32_t cond = c.spec_diff.outside[k].colour_only ? conds[k] : 0;
    if (cond & lighting::kUndefinedDirection) {
      ++undefined;
      continue;
    }
    cover = cover && (cond & kRange) != 0;
    conditions |= cond & kRange;
  }
  c.spec_diff.undefined_by_gl = undefined;
  c.spec_diff.out_of_tolerance -= undefined;
  c.spec_conditions = conditions;
  c.spec_conditions_cover = cover && c.spec_diff.out_of_tolerance > 0;
}

// Whether every float-mode vertex outside tolerance has the pattern of two-sided-back-material-x-only:
// a two-sided draw with a per-vertex back material, the position and red channel right, the other
// channels wrong.
bool float_outside_is_back_x_only(const VertexDiff& d, DrawInputs& inputs) {
  if (d.outside.empty() || !d.structure_ok) return false;
  const std::vector<uint32_t> conds = inputs.conditions(d.outside);
  for (std::size_t k = 0; k < conds.size(); ++k) {
    const VertexDiff::Outside& o = d.outside[k];
    if (!o.colour_only || !o.red_within || !(conds[k] & lighting::kTwoSidedPerVertexBackMaterial)) return false;
  }
  return true;
}

}  // namespace

static void name_comparison(SceneComparison& c, const std::filesystem::path& scene_file, const CompareOptions& options) {
  const std::filesystem::path& shown = options.source.empty() ? scene_file : options.source;
  c.scene = shown.string();
  c.scene_name = shown.filename().string();
  c.scene_file = scene_file.string();
}

std::string shown_location(const SceneComparison& c, const scenes::SourceLocation& where) {
  if (c.scene_file.empty() || c.scene_file == c.scene) return where.str();
  return fmt::format("{}, line {} of its scene", c.scene, where.line);
}

std::string not_comparable_summary(const SceneComparison& c) {
  if (c.not_comparable.empty()) return "";
  std::string out = fmt::format("{} of {} frame{} not comparable (", c.not_comparable.size(), c.frames,
                                c.frames == 1 ? "" : "s");
  for (std::size_t i = 0; i < c.not_comparable.size(); ++i) {
    const auto& nc = c.not_comparable[i];
    out += fmt::format("{}frame {}: {}{}", i ? "; " : "", nc.frame, nc.uses, nc.vertices ? ", vertices too" : "");
    if (i == 7 && c.not_comparable.size() > 9) {
      out += fmt::format("; and {} more", c.not_comparable.size() - 8);
      break;
    }
  }
  return out + ")";
}

std::string status_text(const SceneComparison& c) {
  std::string s(verdict_name(c.verdict));
  if (!c.not_comparable.empty()) s += fmt::format(" ({}/{} frames not comparable)", c.not_comparable.size(), c.frames);
  return s;
}

SceneComparison compare_scene(const std::filesystem::path& scene_file, const CompareOptions& options) {
  scenes::Scene scene;
  try {
    scene = scenes::load_scene(scene_file);
  } catch (const scenes::ParseError& e) {
    SceneComparison c;
    name_comparison(c, scene_file, options);
    c.driver = options.driver;
    c.verdict = Verdict::Error;
    c.reference_status = ReferenceRun::Status::BadInput;  // the scene's fault, not the reference's
    c.reason = e.what();
    return c;
  }
  ReferenceOptions ro;
  ro.driver = options.driver;
  ro.time_limit_seconds = options.time_limit_seconds;
  ReferenceServer* server = options.reference_server;
  const ReferenceRun ref = server && server->driver() == options.driver ? server->run(scene_file, ro)
                                                                          : run_reference(scene_file, ro);
  return compare_with_reference(scene_file, scene, ref, options);
}

SceneComparison compare_with_reference(const std::filesystem::path& scene_file, const scenes::Scene& scene,
                                       const ReferenceRun& ref, const CompareOptions& options) {
  SceneComparison c;
  name_comparison(c, scene_file, options);
  c.driver = options.driver;
  c.width = scene.window_width;
  c.height = scene.window_height;
  c.calls = scene.calls.size();
  c.frames = scene.frame_ends.size();
  c.reference_status = ref.status;
  c.reference_env = reference_environment(options.driver);
  c.renderer = ref.renderer;
  c.version = ref.version;
  c.reference_seconds = ref.seconds;
  if (ref.status != ReferenceRun::Status::Ok) {
    c.verdict = Verdict::Error;
    c.reason = fmt::format("reference {}: {}", status_name(ref.status), ref.message);
    return c;
  }

  const auto t0 = std::chrono::steady_clock::now();
  // The engine's side of the comparison has one time limit, its base runs and every variation
  // trial of defect recognition together (each run gets what is left of it).
  const double limit = options.time_limit_seconds;
  const auto seconds_left = [&] {
    return limit > 0.0 ? limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() : 0.0;
  };
  const auto run_limit = [&](const char* what) {
    if (limit <= 0.0) return 0.0;
    const double left = seconds_left();
    if (left <= 0.0)
      throw TimeLimitExceeded(fmt::format("{}: the engine's runs passed the time limit of {} s before {}", scene.path,
                                          limit, what));
    return left;
  };
  EngineOptions eo;
  eo.keep_draws = !ref.color_sums.empty();
  eo.variations = options.variations;
  eo.deviations = options.deviations;
  eo.feedback_pass_vbo = true;  // fl32, fl64 and the defect's variation run are diffed as feedback
  eo.time_limit_seconds = options.time_limit_seconds;  // each engine run, like the reference, stops past it
  // Against llvmpipe the float mode keeps softpipe's order of operations (its tolerance covers
  // llvmpipe's pow approximation) but takes llvmpipe's answers where NaN or infinity meets an
  // operation, which no tolerance can cover.
  eo.llvmpipe_nan = options.driver == Driver::Llvmpipe;
  // Frames are kept by the run whose pixels are compared or shown, and only there: every kept
  // frame is a framebuffer copy (16 bytes a pixel, 32 with the float colours a report's OpenEXR
  // shows), so a long scene's memory is counted once, not once a run.
  const bool compare_pixels = options.driver == Driver::Llvmpipe;
  eo.keep_frames = !compare_pixels && options.keep_images;
  eo.float_colors = options.keep_images;
  const EngineRun<Arithmetic::Float> fl32 = run_engine<Arithmetic::Float>(scene, eo);
  EngineOptions so = eo;  // the spec run keeps its draws' lighting inputs for the attribution
  so.keep_draws = so.keep_draws || options.attribute;
  so.keep_lighting_inputs = options.attribute;
  so.time_limit_seconds = run_limit("the spec mode's run");
  so.keep_frames = false;
  const EngineRun<Arithmetic::Spec> fl64 = run_engine<Arithmetic::Spec>(scene, so);
  c.engine_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Frames that drew with unmodelled state: named, and left out where it changes what is compared.
  std::vector<std::pair<uint32_t, uint32_t>> excluded_draws;  // [first, end) markers of frames whose vertices differ
  for (std::size_t k = 0; k < scene.frames.size(); ++k) {
    const scenes::FrameComparability& fc = scene.frames[k];
    if (fc.comparable()) continue;
    std::string uses = "uses ";
    for (std::size_t i = 0; i < fc.uses.size(); ++i) uses += (i ? ", " : "") + fc.uses[i];
    c.not_comparable.push_back({static_cast<int>(k), uses, fc.vertices_too});
    if (fc.vertices_too && k < fl32.log.frame_draws.size())
      excluded_draws.emplace_back(k == 0 ? 0 : fl32.log.frame_draws[k - 1], fl32.log.frame_draws[k]);
  }
  for (const scenes::Call& call : scene.calls) c.unmodelled_calls += !scenes::is_modelled(call);
  c.notes = scene.notes;
  const auto compared = [&](const auto& items) { return without_draws(items, excluded_draws); };
  c.float_diff = diff_vertices(Arithmetic::Float, options.driver, compared(fl32.feedback), compared(ref.feedback));
  c.spec_diff = diff_vertices(Arithmetic::Spec, options.driver, compared(fl64.feedback), compared(ref.feedback));
  DrawInputs draw_inputs(scene, so, fl64);
  if (c.spec_diff.structure_ok && c.spec_diff.out_of_tolerance) classify_spec_outside(c, draw_inputs);
  if (options.attribute) {
    c.attributions = attribute_worst_vertices(c.float_diff, fl64.draws);
    for (const auto& d : fl64.draws) {
      const std::string key = d.key.describe();
      auto it = std::find_if(c.lighting_keys.begin(), c.lighting_keys.end(), [&](const auto& k) { return k.first == key; });
      if (it == c.lighting_keys.end()) c.lighting_keys.emplace_back(key, 1);
      else ++it->second;
      if (d.lighting_inputs && d.key.lighting) c.last_lighting_state = describe_lighting(d.lighting_inputs->derived);
    }
  }
  if (!ref.color_sums.empty()) {
    c.float_sums = diff_color_sums(options.driver, fl32.draws, ref.color_sums);
    c.spec_sums = diff_color_sums(options.driver, fl64.draws, ref.color_sums);
  }
  c.error_mismatches = modelled_only(scene, diff_errors(fl32.log.errors, ref.errors));
  // The rasterizer reproduces llvmpipe's rules; softpipe rasterizes differently, so pixels are
  // compared against llvmpipe only, from a float-mode run with llvmpipe's program arithmetic.
  ColorSumDiff llvmpipe_sums;  // the colour sums of the llvmpipe flavour (against llvmpipe)
  EngineOptions lo = eo;
  lo.llvmpipe_program = true;
  lo.feedback_pass_vbo = false;  // its pixels are compared with the render pass
  lo.keep_frames = true;
  if (compare_pixels) {
    lo.time_limit_seconds = run_limit("the run with llvmpipe's program arithmetic");
    const EngineRun<Arithmetic::Float> lp = run_engine<Arithmetic::Float>(scene, lo);
    c.llvmpipe_diff = diff_vertices(Arithmetic::Float, Driver::Llvmpipe, compared(lp.feedback), compared(ref.feedback));
    if (!ref.color_sums.empty()) llvmpipe_sums = diff_color_sums(options.driver, lp.draws, ref.color_sums);
    c.pixels = diff_frames(lp.frames, ref.frames);
    mark_not_comparable(c.pixels, c.not_comparable);
    c.engine_frames = lp.frames.size();
    c.reference_frames = ref.frames.size();
    if (options.keep_images) c.engine_images = lp.frames;
  } else if (options.keep_images) {
    c.engine_images = fl32.frames;
  }
  // The reference's z comes from its float transform and clipper, which round relative to the
  // terms they cancel (random seeds 313, 524, 538: 4 to 16 depth steps from the exact value).
  // Where the float mode, with that arithmetic, matches the reference, a spec-mode vertex whose z
  // alone differs, within kSpecWindowZRounding, is that rounding, not the equation's: counted apart.
  // Against llvmpipe the llvmpipe flavour matching counts as the float mode matching (an
  // amplified power, random seed 527: colours of 1e20, 2.5e-5 relative apart, all clamped to 1).
  if (c.spec_diff.structure_ok && c.spec_diff.out_of_tolerance &&
      (c.float_diff.pass() || (compare_pixels && c.llvmpipe_diff.pass()))) {
    uint64_t rounded = 0, saturated = 0, slivers = 0;
    for (const VertexDiff::Outside& o : c.spec_diff.outside) {
      if (o.facing_rounding) ++slivers;
      else rounded += o.z_rounding_only, saturated += o.saturated_only;
    }
    c.spec_diff.z_rounding_by_reference = rounded;
    c.spec_diff.saturated_by_reference = saturated;
    c.spec_diff.facing_by_reference = slivers;
    c.spec_diff.out_of_tolerance -= std::min(rounded + saturated + slivers, c.spec_diff.out_of_tolerance);
  }
  // The same for the colour sums: where every spec-mode sum outside is saturated on both sides
  // and the float mode's sums match the reference (against llvmpipe: or the llvmpipe flavour's,
  // random seed 1800: sums of 1e26 from an amplified power), GL's clamp gives the same colour.
  if (c.spec_sums.out_of_tolerance && c.spec_sums.saturated == c.spec_sums.out_of_tolerance &&
      ((c.float_sums.pass() && c.float_diff.pass()) ||
       (compare_pixels && llvmpipe_sums.pass() && c.llvmpipe_diff.pass()))) {
    c.spec_sums.saturated_by_reference = c.spec_sums.saturated;
    c.spec_sums.out_of_tolerance = 0;
  }
  if (options.keep_images) c.reference_images = ref.frames;
  for (GLError e : ref.errors) c.calls_with_errors += e != GLError::NoError;

  std::vector<std::string> problems;
  // Against llvmpipe the float mode with llvmpipe's program arithmetic is the model (its window
  // coordinates come from the JIT's fused viewport multiply-add): where the plain float mode's
  // feedback differs in structure only because a degenerate triangle's facing rests on the last
  // bit of those coordinates, and the llvmpipe flavour matches, the structure is judged by it.
  // Likewise where the structure agrees but every vertex outside lies in a sliver on both sides
  // (Outside::facing_rounding): another sliver of the same fan was kept (random seed 1542: a
  // cone's apex under a perspective on the modelview stack).
  const bool float_outside_in_slivers =
      c.float_diff.structure_ok && c.float_diff.out_of_tolerance &&
      std::all_of(c.float_diff.outside.begin(), c.float_diff.outside.end(),
                  [](const VertexDiff::Outside& o) { return o.facing_rounding; });
  c.structure_from_llvmpipe_program = compare_pixels && (!c.float_diff.structure_ok || float_outside_in_slivers) &&
                                      c.llvmpipe_diff.structure_ok && c.llvmpipe_diff.pass();
  // The same for colours: against llvmpipe the plain float mode keeps softpipe's order of
  // operations, with a tolerance for llvmpipe's pow approximation, which an amplified power can
  // exceed (random seed 527: (n.h)^114.8 with n.h > 1, 2e-5 relative); the llvmpipe flavour
  // computes that pow as llvmpipe does. Only where every vertex outside is outside in colour alone
  // and the spec mode, the exact equation, is within its tolerance: a defect of llvmpipe's program
  // (llvmpipe-pow-zero-zero), which the llvmpipe flavour reproduces too, leaves the spec mode out.
  c.colours_from_llvmpipe_program =
      compare_pixels && c.float_diff.structure_ok && c.float_diff.out_of_tolerance && c.llvmpipe_diff.pass() &&
      c.spec_diff.structure_ok && c.spec_diff.out_of_tolerance == 0 &&
      std::all_of(c.float_diff.outside.begin(), c.float_diff.outside.end(),
                  [](const VertexDiff::Outside& o) { return o.colour_only; });
  if (c.structure_from_llvmpipe_program || c.colours_from_llvmpipe_program) {
  } else if (!c.float_diff.structure_ok) {
    problems.push_back("feedback structure: " + c.float_diff.structure_message);
  } else if (c.float_diff.out_of_tolerance) {
    problems.push_back(fmt::format("{} vertices outside tolerance (float mode)", c.float_diff.out_of_tolerance));
  }
  // The same for the colour sums (random seed 812: one sum of an amplified power).
  c.sums_from_llvmpipe_program = compare_pixels && c.float_sums.out_of_tolerance && llvmpipe_sums.pass() &&
                                 c.spec_sums.out_of_tolerance == 0 && c.llvmpipe_diff.pass();
  if (c.float_sums.out_of_tolerance && !c.sums_from_llvmpipe_program)
    problems.push_back(fmt::format("{} colour sums outside tolerance (float mode)", c.float_sums.out_of_tolerance));
  if (c.spec_sums.out_of_tolerance)
    problems.push_back(fmt::format("{} colour sums outside tolerance (spec mode)", c.spec_sums.out_of_tolerance));
  if (c.spec_diff.structure_ok && c.spec_diff.out_of_tolerance)
    problems.push_back(fmt::format("{} vertices outside tolerance (spec mode)", c.spec_diff.out_of_tolerance));
  if (c.engine_frames != c.reference_frames)
    problems.push_back(fmt::format("the engine rendered {} frames, the reference {}", c.engine_frames, c.reference_frames));
  for (const PixelDiff& p : c.pixels) {
    if (p.pass()) continue;
    problems.push_back(fmt::format("frame {}: {}", p.frame, p.verdict_line()));
    break;
  }
  if (!c.error_mismatches.empty()) {
    const ErrorMismatch& m = c.error_mismatches.front();
    problems.push_back(fmt::format("{} calls with different GL errors, first {} at {}: engine {}, reference {}",
                                   c.error_mismatches.size(), scenes::fn_name(scene.calls[m.call].fn),
                                   shown_location(c, scene.calls[m.call].where), gl_error_name(m.engine),
                                   gl_error_name(m.reference)));
  }
  c.defect = known_defect_for(c.scene_name, std::string(driver_name(options.driver)));
  // A variation changes the float mode, which rounds as the reference does. It can explain only a
  // difference that the float mode shows (vertices, colour sums, pixels, frames or GL errors): where
  // the float mode matches and only the spec mode differs, every variation would "match" without
  // explaining anything, so none is credited.
  bool pixels_pass = c.engine_frames == c.reference_frames;
  for (const PixelDiff& p : c.pixels) pixels_pass = pixels_pass && p.pass();
  const bool float_side_differs = (!c.float_diff.pass() && !c.structure_from_llvmpipe_program &&
                                   !c.colours_from_llvmpipe_program) ||
                                  (c.float_sums.out_of_tolerance && !c.sums_from_llvmpipe_program) || !pixels_pass ||
                                  !c.error_mismatches.empty();
  // The engine with these variations on: whether it matches the reference in everything compared
  // (vertices, colour sums, GL errors and, against llvmpipe, pixels), and how many of its vertices
  // are still outside tolerance (what a pair of variations is chosen by).
  struct VariationTrial {
    bool explains = false;
    bool structure_ok = false;
    uint64_t vertices_outside = 0;
    uint64_t sums_outside = UINT64_MAX;  // colour sums outside tolerance, where the vertices pass
    double colour_difference = 0.0;  // summed over every compared vertex and channel
    // Every vertex still outside has two-sided-back-material-x-only's signature, and the GL
    // errors match: this variation's defect and that one together explain the difference.
    bool rest_is_back_x_only = false;
  };
  const auto colour_difference = [](const VertexDiff& d) {
    double sum = 0.0;
    for (int q = kR; q <= kA; ++q) sum += d.stats[q].sum_abs;
    return sum;
  };
  // Whether a trial is nearer the reference than (outside, difference): fewer vertices outside
  // tolerance or, as many, a smaller colour difference.
  const auto nearer = [](const VariationTrial& t, uint64_t outside, double difference) {
    return t.vertices_outside < outside || (t.vertices_outside == outside && t.colour_difference < difference);
  };
  // The comparison's own colour sums outside tolerance (none where llvmpipe's arithmetic matched
  // them), for a trial that mends the sums where the vertices already matched (random seed 4637).
  const uint64_t base_sums = c.sums_from_llvmpipe_program ? 0 : c.float_sums.out_of_tolerance;
  const auto mends_sums = [&](const VariationTrial& t) {
    return t.vertices_outside == 0 && c.float_diff.pass() && t.sums_outside < base_sums;
  };
  // two-sided-back-material-x-only in pixels alone: every differing pixel's red right and its
  // coverage the same, in a scene with such a draw (feedback and the colour sums carry no wrong
  // channel where it is the back secondary colour, which neither shows).
  const auto pixels_back_x_only = [&](const std::vector<PixelDiff>& frames) {
    return std::all_of(frames.begin(), frames.end(),
                       [](const PixelDiff& p) { return p.pass() || (p.max_diff[0] == 0 && p.coverage_mismatches == 0); }) &&
           draw_inputs.any_draw_has(lighting::kTwoSidedPerVertexBackMaterial);
  };
  const auto try_variations_once = [&](uint32_t bits, double seconds) {
    VariationTrial t;
    EngineOptions with = eo;
    with.variations |= bits;
    with.time_limit_seconds = seconds;
    const EngineRun<Arithmetic::Float> quirk = run_engine<Arithmetic::Float>(scene, with);
    VertexDiff q = diff_vertices(Arithmetic::Float, options.driver, compared(quirk.feedback), compared(ref.feedback));
    // Against llvmpipe, as for the comparison itself: where the structure differs only by a
    // degenerate triangle's facing, the run with llvmpipe's program arithmetic judges it.
    EngineOptions lo_with = with;
    lo_with.llvmpipe_program = true;
    lo_with.feedback_pass_vbo = false;
    lo_with.keep_frames = true;  // its pixels are compared
    lo_with.float_colors = false;
    std::optional<EngineRun<Arithmetic::Float>> lq;
    // Likewise where every vertex left outside lies in a sliver (another kept, or one culled on
    // one side only) or has colours apart only above 1 on both sides, by llvmpipe's pow amplified
    // (random seed 527: colours of 1e28 with the defect color3-keeps-stale-alpha), and the
    // llvmpipe flavour matches exactly; a colour GL's clamp would tell apart stays the float
    // mode's to judge.
    const bool rounding_only =
        !q.outside.empty() && std::all_of(q.outside.begin(), q.outside.end(), [](const VertexDiff::Outside& o) {
          return o.saturated_only || o.facing_rounding;
        });
    if (compare_pixels && (!q.structure_ok || rounding_only)) {
      lq = run_engine<Arithmetic::Float>(scene, lo_with);
      VertexDiff lqd = diff_vertices(Arithmetic::Float, Driver::Llvmpipe, compared(lq->feedback), compared(ref.feedback));
      if (q.structure_ok ? lqd.pass() : lqd.structure_ok) q = std::move(lqd);
    }
    t.structure_ok = q.structure_ok;
    t.vertices_outside = q.out_of_tolerance;
    t.colour_difference = colour_difference(q);
    if (!q.pass()) {
      t.rest_is_back_x_only = float_outside_is_back_x_only(q, draw_inputs) &&
                              modelled_only(scene, diff_errors(quirk.log.errors, ref.errors)).empty();
      return t;
    }
    t.sums_outside = 0;
    if (!ref.color_sums.empty()) {
      t.sums_outside = diff_color_sums(options.driver, quirk.draws, ref.color_sums).out_of_tolerance;
      // Against llvmpipe its program's arithmetic judges the sums, as for the comparison itself
      // (random seed 4902: an amplified power's sums of 1.8e4 beside the defect's).
      if (t.sums_outside && compare_pixels) {
        if (!lq) lq = run_engine<Arithmetic::Float>(scene, lo_with);
        t.sums_outside = std::min(t.sums_outside, diff_color_sums(options.driver, lq->draws, ref.color_sums).out_of_tolerance);
      }
      if (t.sums_outside) return t;
    }
    if (!modelled_only(scene, diff_errors(quirk.log.errors, ref.errors)).empty()) return t;
    if (!compare_pixels) {
      t.explains = true;
      return t;
    }
    if (!lq) lq = run_engine<Arithmetic::Float>(scene, lo_with);
    if (lq->frames.size() != ref.frames.size()) return t;
    std::vector<PixelDiff> qp = diff_frames(lq->frames, ref.frames);
    mark_not_comparable(qp, c.not_comparable);
    t.explains = std::all_of(qp.begin(), qp.end(), [](const PixelDiff& p) { return p.pass(); });
    // Vertices, sums and errors mended, the pixels left with the signature's pattern (random seed
    // 1868: a projective modelview's normal matrix, and a back specular tracking the colour).
    t.rest_is_back_x_only = !t.explains && pixels_back_x_only(qp);
    return t;
  };
  // Recognition stops at the time limit: every trial after it explains nothing, and a failure
  // says that it stopped (a scene whose engine run takes seconds would otherwise try some 190
  // variations and their pairs for minutes).
  bool recognition_stopped = false;
  int trials = 0;
  const auto try_variations = [&](uint32_t bits) {
    if (recognition_stopped) return VariationTrial{};
    double seconds = 0.0;
    if (limit > 0.0 && (seconds = seconds_left()) <= 0.0) {
      recognition_stopped = true;
      return VariationTrial{};
    }
    try {
      ++trials;
      return try_variations_once(bits, seconds);
    } catch (const TimeLimitExceeded&) {
      recognition_stopped = true;
      return VariationTrial{};
    }
  };
  const auto defect_with_signature = [&](uint32_t bit) -> const KnownDefect* {
    const auto& all = known_defects();
    const auto it = std::find_if(all.begin(), all.end(), [&](const KnownDefect& d) {
      return d.signature == bit && std::find(d.drivers.begin(), d.drivers.end(), driver_name(options.driver)) != d.drivers.end();
    });
    return it == all.end() ? nullptr : &*it;
  };
  // The first registered defect, in the registry's order, whose variation for this driver
  // explains the whole difference on its own; failing that, the first two together (a scene can
  // meet two defects at once, and the data shows no need for more). Pairs of the variations that
  // each bring the float mode closer to the reference (fewer vertices outside tolerance or, as
  // many outside, a smaller colour difference) are tried first, then every other pair: two
  // defects on the same vertices can each change nothing alone (under a projective modelview,
  // normal-matrix-4x4-inverse and vertex-w-not-divided each leave n.VP on the same side of 0).
  const auto recognise = [&]() -> const KnownDefect* {
    if (!float_side_differs) return nullptr;
    std::vector<std::pair<const KnownDefect*, uint32_t>> helping, others;
    const KnownDefect* with_signature = nullptr;
    uint64_t with_signature_outside = 0;
    // Only where the signature alone does not hold (the signature's own defect is named by it).
    // (in the vertices, or in the pixels alone where everything else matches)
    const bool base_is_back_x_only =
        float_outside_is_back_x_only(c.float_diff, draw_inputs) ||
        (c.float_diff.pass() && c.float_sums.out_of_tolerance == 0 && !pixels_pass && pixels_back_x_only(c.pixels));
    const double base_difference = colour_difference(c.float_diff);
    for (const KnownDefect& d : known_defects()) {
      const KnownDefect::Variation* v = d.variation_for(std::string(driver_name(options.driver)));
      if (!v || (options.variations & v->bit) != 0) continue;
      const VariationTrial t = try_variations(v->bit);
      if (t.explains) return &d;
      // A variation that mends the feedback's structure (the same tokens in the same order)
      // comes closer whatever its colours.
      const bool closer = (!c.float_diff.structure_ok && t.structure_ok) ||
                          nearer(t, c.float_diff.out_of_tolerance, base_difference) || mends_sums(t);
      (t.structure_ok && closer ? helping : others).emplace_back(&d, v->bit);
      // From not the signature to exactly the signature: the variation explains everything but
      // the signature's channels, even where it moves those further (random seed 2875: shininess
      // 0 under an attenuated light mends red, and green and blue, the stale channels, move). The
      // one leaving the fewest vertices to the signature, the first of equals.
      if (t.rest_is_back_x_only && !base_is_back_x_only &&
          (!with_signature || t.vertices_outside < with_signature_outside)) {
        with_signature = &d;
        with_signature_outside = t.vertices_outside;
      }
    }
    // A defect with a variation and two-sided-back-material-x-only (no variation: its wrong
    // channels are stale registers) on the same vertices: the variation leaves exactly the
    // signature's pattern (on its own the signature fails, the other defect moving red too).
    if (with_signature) {
      if (const KnownDefect* x_only = defect_with_signature(lighting::kTwoSidedPerVertexBackMaterial)) {
        c.second_defect = x_only;
        c.second_by_signature = true;
        c.spec_conditions |= lighting::kTwoSidedPerVertexBackMaterial;
        return with_signature;
      }
    }
    // Pairs also where only the colour sums or the pixels differ (two defects in the secondary
    // colour, which feedback does not carry), or the structure (one defect adds or removes
    // primitives, the other changes colours).
    const std::size_t first_other = helping.size();
    helping.insert(helping.end(), others.begin(), others.end());
    // The closest pair, for a third defect if no pair explains the difference.
    std::size_t best_i = 0, best_j = 0;
    VariationTrial best;
    bool have_best = false;
    // The first pair whose variations leave exactly two-sided-back-material-x-only's pattern
    // (random seed 2875: a projective modelview's two defects and a back specular tracking the
    // colour), named with it where no pair explains everything.
    std::optional<std::pair<std::size_t, std::size_t>> pair_with_signature;
    for (const bool among_helping : {true, false})
      for (std::size_t i = 0; i < helping.size(); ++i)
        for (std::size_t j = i + 1; j < helping.size(); ++j) {
          if ((j < first_other) != among_helping) continue;  // each pair once: helping pairs first
          const VariationTrial t = try_variations(helping[i].second | helping[j].second);
          if (t.explains) {
            c.second_defect = helping[j].first;
            return helping[i].first;
          }
          const bool closer =
              t.structure_ok && (!have_best || nearer(t, best.vertices_outside, best.colour_difference));
          if (closer) best = t, best_i = i, best_j = j, have_best = true;
          // (No single variation left the signature, or it would be named above: a pair that
          // does needs both, as under a projective modelview.)
          if (t.rest_is_back_x_only && !base_is_back_x_only && !pair_with_signature)
            pair_with_signature = {i, j};
        }
    if (pair_with_signature) {
      if (const KnownDefect* x_only = defect_with_signature(lighting::kTwoSidedPerVertexBackMaterial)) {
        c.second_defect = helping[pair_with_signature->second].first;
        c.third_defect = x_only;
        c.third_by_signature = true;
        c.spec_conditions |= lighting::kTwoSidedPerVertexBackMaterial;
        return helping[pair_with_signature->first].first;
      }
    }
    // Three defects at once (random seed 461: a projective modelview's two with a pending
    // glMaterial): the closest pair with each other variation, greedily, not every triple.
    if (!have_best) return nullptr;
    const uint32_t pair_bits = helping[best_i].second | helping[best_j].second;
    std::size_t best_k = 0;
    VariationTrial best_triple;
    bool have_triple = false;
    for (std::size_t k = 0; k < helping.size(); ++k) {
      if (k == best_i || k == best_j) continue;
      const VariationTrial t = try_variations(pair_bits | helping[k].second);
      if (t.explains) {
        c.second_defect = helping[best_j].first;
        c.third_defect = helping[k].first;
        return helping[best_i].first;
      }
      if (t.structure_ok && (!have_triple || nearer(t, best_triple.vertices_outside, best_triple.colour_difference)))
        best_triple = t, best_k = k, have_triple = true;
    }
    // Four (random seed 3854 on llvmpipe: a pending glMaterial, shininess 0, a glColor3f after
    // glColor4f and llvmpipe's pow(0, 0)): the closest triple with each other one, greedily.
    if (!have_triple) return nullptr;
    for (std::size_t l = 0; l < helping.size(); ++l) {
      if (l == best_i || l == best_j || l == best_k) continue;
      if (try_variations(pair_bits | helping[best_k].second | helping[l].second).explains) {
        c.second_defect = helping[best_j].first;
        c.third_defect = helping[best_k].first;
        c.fourth_defect = helping[l].first;
        return helping[best_i].first;
      }
    }
    return nullptr;
  };
  // The registered defect with a signature: where only the spec mode differs, every condition
  // its vertices outside tolerance meet must belong to a defect for this driver; where the float
  // mode differs, its vertices outside tolerance must all show two-sided-back-material-x-only's
  // pattern (the pixels and colour sums follow from those colours, as for the listed scene).
  const auto by_signature = [&]() -> const KnownDefect* {
    if (float_side_differs) {
      if (!c.error_mismatches.empty() || c.engine_frames != c.reference_frames) return nullptr;
      // The pattern in the vertices, or in the pixels alone (pixels_back_x_only).
      const bool pixels_only = c.float_diff.pass() && c.float_sums.out_of_tolerance == 0 && !pixels_pass;
      if (pixels_only) {
        if (!pixels_back_x_only(c.pixels)) return nullptr;
      } else if (!float_outside_is_back_x_only(c.float_diff, draw_inputs)) {
        return nullptr;
      }
      c.spec_conditions = lighting::kTwoSidedPerVertexBackMaterial;
      return defect_with_signature(lighting::kTwoSidedPerVertexBackMaterial);
    }
    if (c.spec_sums.out_of_tolerance || !c.spec_conditions_cover) return nullptr;
    const KnownDefect* first = nullptr;
    for (uint32_t bit = 1; bit != 0 && bit <= c.spec_conditions; bit <<= 1) {
      if (!(c.spec_conditions & bit)) continue;
      const KnownDefect* d = defect_with_signature(bit);
      if (!d) return nullptr;
      if (!first) first = d;
    }
    return first;
  };
  if (problems.empty()) {
    c.verdict = Verdict::Pass;
    c.reason = c.defect ? "within tolerance (the listed reference defect " + c.defect->id + " did not show)"
                        : "within tolerance";
    if (c.sums_from_llvmpipe_program)
      c.reason += fmt::format("; {} of the float mode's colour sums are outside its tolerance for llvmpipe's pow "
                              "approximation, and the float mode with llvmpipe's program arithmetic matches them",
                              c.float_sums.out_of_tolerance);
    if (c.colours_from_llvmpipe_program)
      c.reason += fmt::format("; {} of the float mode's vertex colours are outside its tolerance for llvmpipe's pow "
                              "approximation (an amplified power), and the float mode with llvmpipe's program "
                              "arithmetic matches them",
                              c.float_diff.out_of_tolerance);
    if (c.structure_from_llvmpipe_program)
      c.reason += "; the float mode's feedback differs in structure or in which sliver it keeps (a degenerate triangle's facing rests on the last "
                  "bit of its window coordinates, which llvmpipe's JIT computes with a fused multiply-add), the float "
                  "mode with llvmpipe's program arithmetic matches it exactly";
    // Never a silent pass: say what was not compared.
    if (const std::string nc = not_comparable_summary(c); !nc.empty()) c.reason += "; " + nc;
    if (c.spec_diff.undefined_by_gl)
      c.reason += fmt::format("; {} vertices whose value GL leaves undefined (the direction of a zero vector, a singular modelview's normal) are "
                              "compared in the float mode only",
                              c.spec_diff.undefined_by_gl);
    if (c.spec_diff.saturated_by_reference || c.spec_sums.saturated_by_reference)
      c.reason += fmt::format("; {} vertex colours and {} colour sums differ in the spec mode only above 1, where GL's "
                              "clamp makes them equal (the reference's float rounding, amplified; the float mode "
                              "matches them)",
                              c.spec_diff.saturated_by_reference, c.spec_sums.saturated_by_reference);
    if (c.spec_diff.z_rounding_by_reference)
      c.reason += fmt::format("; {} vertices' z differs in the spec mode by the reference's float transform and "
                              "clipping only (the float mode, computing as it does, matches them)",
                              c.spec_diff.z_rounding_by_reference);
    if (c.spec_diff.facing_by_reference)
      c.reason += fmt::format("; {} vertices lie in slivers whose winding is below float resolution, where the "
                              "reference's rounding chose which to cull or which face to take (the float mode "
                              "matches them)",
                              c.spec_diff.facing_by_reference);
  } else if (c.defect && !c.defect->variation_for(std::string(driver_name(options.driver)))) {
    c.verdict = Verdict::KnownDefect;
    // Some defects are the reference's single-precision arithmetic itself: the float mode,
    // rounding as the reference does, then matches it and only the spec mode differs.
    const bool float_matches = c.float_diff.pass() && !c.float_sums.out_of_tolerance && pixels_pass &&
                               c.error_mismatches.empty();
    c.reason = c.defect->id +
               (float_matches ? " (the float mode, rounding as the reference does, matches it): "
                              : " (not reproducible by the engine): ") +
               problems.front();
  } else if (c.defect) {
    // The difference is the listed defect only if the engine with the defect's variation on
    // reproduces the reference.
    const KnownDefect::Variation& variation = *c.defect->variation_for(std::string(driver_name(options.driver)));
    if (float_side_differs && try_variations(variation.bit).explains) {
      c.verdict = Verdict::KnownDefect;
      c.reason = fmt::format("{}: {}; the engine with variation {} matches the reference", c.defect->id,
                             problems.front(), variation.name);
    } else if (!float_side_differs) {
      c.verdict = Verdict::Fail;
      c.reason = fmt::format("{} (the listed defect {} does not show: the float mode matches the reference without "
                             "variation {}, and only the spec mode differs)",
                             problems.front(), c.defect->id, variation.name);
    } else {
      c.verdict = Verdict::Fail;
      c.reason = fmt::format("{} (not explained by the listed defect {}: with variation {} the engine still differs)",
                             problems.front(), c.defect->id, variation.name);
      if (recognition_stopped)
        c.reason = fmt::format("{} (the listed defect {} was not tried: the time limit of {} s passed first)",
                               problems.front(), c.defect->id, limit);
    }
  } else if (const KnownDefect* d = options.recognise_defects ? recognise() : nullptr) {
    // A scene nobody listed (a program, a trace, a user's scene) meeting a registered defect:
    // named by its behaviour, the way the listed scenes are confirmed.
    c.defect = d;
    c.defect_by_behaviour = true;
    c.verdict = Verdict::KnownDefect;
    const std::string driver(driver_name(options.driver));
    if (c.second_defect && c.second_by_signature)
      c.reason = fmt::format("{} and {}: {}; recognised by behaviour and signature: the engine with variation {} matches "
                             "the reference except where {} (the second defect's signature; it has no variation)",
                             d->id, c.second_defect->id, problems.front(), d->variation_for(driver)->name,
                             lighting::describe_spec_conditions(lighting::kTwoSidedPerVertexBackMaterial));
    else if (c.third_defect && c.third_by_signature)
      c.reason = fmt::format("{}, {} and {}: {}; recognised by behaviour and signature: the engine with variations {} and {} "
                             "together matches the reference except where {} (the third defect's signature; it has no "
                             "variation)",
                             d->id, c.second_defect->id, c.third_defect->id, problems.front(),
                             d->variation_for(driver)->name, c.second_defect->variation_for(driver)->name,
                             lighting::describe_spec_conditions(lighting::kTwoSidedPerVertexBackMaterial));
    else if (c.fourth_defect)
      c.reason = fmt::format("{}, {}, {} and {}: {}; recognised by their behaviour: the engine with variations {}, {}, {} "
                             "and {} together matches the reference (no three of those tried do)",
                             d->id, c.second_defect->id, c.third_defect->id, c.fourth_defect->id, problems.front(),
                             d->variation_for(driver)->name, c.second_defect->variation_for(driver)->name,
                             c.third_defect->variation_for(driver)->name, c.fourth_defect->variation_for(driver)->name);
    else if (c.third_defect)
      c.reason = fmt::format("{}, {} and {}: {}; recognised by their behaviour: the engine with variations {}, {} and {} "
                             "together matches the reference (no two of them do)",
                             d->id, c.second_defect->id, c.third_defect->id, problems.front(),
                             d->variation_for(driver)->name, c.second_defect->variation_for(driver)->name,
                             c.third_defect->variation_for(driver)->name);
    else if (c.second_defect)
      c.reason = fmt::format("{} and {}: {}; recognised by their behaviour: the engine with variations {} and {} together "
                             "matches the reference (neither alone does)",
                             d->id, c.second_defect->id, problems.front(), d->variation_for(driver)->name,
                             c.second_defect->variation_for(driver)->name);
    else
      c.reason = fmt::format("{}: {}; recognised by its behaviour: the engine with variation {} matches the reference",
                             d->id, problems.front(), d->variation_for(driver)->name);
  } else if (const KnownDefect* signed_defect = options.recognise_defects ? by_signature() : nullptr) {
    // Every vertex outside tolerance meets a registered defect's signature: an input beyond
    // float's range where only the spec mode differs, or two-sided-back-material-x-only's pattern.
    c.defect = signed_defect;
    c.defect_by_behaviour = true;
    c.defect_by_signature = true;
    c.verdict = Verdict::KnownDefect;
    c.reason = fmt::format("{}: {}; recognised by its signature: {}", signed_defect->id, problems.front(),
                           lighting::describe_spec_conditions(c.spec_conditions));
    if (!float_side_differs) c.reason += "; the float mode, rounding as the reference does, matches the reference";
  } else {
    c.verdict = Verdict::Fail;
    c.reason = problems.front();
    for (std::size_t i = 1; i < problems.size(); ++i) c.reason += "; " + problems[i];
    if (!float_side_differs && options.variations)
      c.reason += "; with the variations given the float mode matches the reference (the spec mode follows GL and "
                  "takes no variation)";
    else if (!float_side_differs)
      c.reason += "; the float mode, rounding as the reference does, matches the reference: the exact equation and "
                  "the reference's single precision part here, and no registered defect names it";
    if (recognition_stopped)
      c.reason += fmt::format("; defect recognition stopped at the time limit of {} s after {} variation trials, so a "
                              "known defect may still explain it (--time-limit)",
                              limit, trials);
  }
  return c;
}

namespace {

void print_diff(std::ostream& os, const char* label, const VertexDiff& d) {
  if (d.undefined_by_gl)
    os << fmt::format("  {} vertices whose value GL leaves undefined (the direction of a zero vector, a singular modelview's normal) are compared in "
                      "the float mode only\n",
                      d.undefined_by_gl);
  if (d.z_rounding_by_reference)
    os << fmt::format("  {} vertices' z differs only by the reference's float transform and clipping (the float mode "
                      "matches them)\n",
                      d.z_rounding_by_reference);
  if (d.saturated_by_reference)
    os << fmt::format("  {} vertices' colours differ only above 1, where GL's clamp makes them equal (the float mode "
                      "matches them)\n",
                      d.saturated_by_reference);
  if (d.clip_rotations)
    os << fmt::format("  {} clipped triangles match from another starting vertex (where the clipper began; GL does not "
                      "order a clipped polygon's vertices)\n",
                      d.clip_rotations);
  if (d.facing_by_reference)
    os << fmt::format("  {} vertices lie in slivers whose winding is below float resolution, culled or faced by the "
                      "reference's rounding (the float mode matches them)\n",
                      d.facing_by_reference);
  if (!d.structure_ok) {
    os << fmt::format("  {:<6} structure differs: {}\n", label, d.structure_message);
    return;
  }
  os << fmt::format("  {:<6} {:>12} {:>12} {:>10}\n", label, "max abs", "mean abs", "max ulps");
  for (int q = 0; q < kQuantities; ++q) {
    const QuantityStats& s = d.stats[q];
    os << fmt::format("    {:<4} {:>12.4e} {:>12.4e} {:>10.0f}\n", quantity_name(q), s.max_abs, s.mean_abs(),
                      s.max_ulps);
  }
  if (d.vertices) {
    const VertexPair& w = d.worst_color;
    os << fmt::format("    worst colour: draw {} token {} vertex {} (stream index {}): engine ({:.9g}, {:.9g}, {:.9g}, {:.9g})"
                      " reference ({:.9g}, {:.9g}, {:.9g}, {:.9g})\n",
                      w.draw, w.item, w.slot, w.stream_index, w.engine.color.x, w.engine.color.y, w.engine.color.z,
                      w.engine.color.w, w.reference.color.x, w.reference.color.y, w.reference.color.z,
                      w.reference.color.w);
    const VertexPair& p = d.worst_position;
    os << fmt::format("    worst position: draw {} token {} vertex {} (stream index {}): engine ({:.9g}, {:.9g}, {:.9g})"
                      " reference ({:.9g}, {:.9g}, {:.9g})\n",
                      p.draw, p.item, p.slot, p.stream_index, p.engine.window.x, p.engine.window.y, p.engine.window.z,
                      p.reference.window.x, p.reference.window.y, p.reference.window.z);
  }
  os << fmt::format("    {} vertices outside tolerance\n", d.out_of_tolerance);
  if (d.undefined_by_gl && !d.violations.empty())
    os << fmt::format("    (the lines below may include the {} vertices GL leaves undefined)\n", d.undefined_by_gl);
  for (const std::string& v : d.violations) os << "      " << v << "\n";
}

void print_sums(std::ostream& os, const char* label, const ColorSumDiff& d) {
  os << fmt::format("  {:<6} max abs r/g/b {:.4e} {:.4e} {:.4e}, max ulps {:.0f} {:.0f} {:.0f}; {} outside tolerance\n",
                    label, d.stats[0].max_abs, d.stats[1].max_abs, d.stats[2].max_abs, d.stats[0].max_ulps,
                    d.stats[1].max_ulps, d.stats[2].max_ulps, d.out_of_tolerance);
  if (d.vertices)
    os << fmt::format("    worst: stream index {}: engine ({:.9g}, {:.9g}, {:.9g}) reference ({:.9g}, {:.9g}, {:.9g})\n",
                      d.worst_stream_index, d.worst_engine.x, d.worst_engine.y, d.worst_engine.z,
                      d.worst_reference.x, d.worst_reference.y, d.worst_reference.z);
  for (const std::string& v : d.violations) os << "      " << v << "\n";
}

nlohmann::json sums_json(const ColorSumDiff& d) {
  nlohmann::json j;
  j["vertices"] = d.vertices;
  j["missing"] = d.missing;
  j["out_of_tolerance"] = d.out_of_tolerance;
  for (int c = 0; c < 3; ++c)
    j["quantities"][std::string(quantity_name(kR + c))] = {
        {"max_abs", d.stats[c].max_abs}, {"mean_abs", d.stats[c].mean_abs()}, {"max_ulps", d.stats[c].max_ulps}};
  j["worst"] = {{"stream_index", d.worst_stream_index},
                {"engine", {d.worst_engine.x, d.worst_engine.y, d.worst_engine.z}},
                {"reference", {d.worst_reference.x, d.worst_reference.y, d.worst_reference.z}}};
  j["violations"] = d.violations;
  return j;
}

nlohmann::json stats_json(const VertexDiff& d) {
  nlohmann::json j;
  j["structure_ok"] = d.structure_ok;
  if (!d.structure_ok) j["structure_message"] = d.structure_message;
  j["vertices"] = d.vertices;
  j["stale_colors"] = d.stale_colors;
  j["out_of_tolerance"] = d.out_of_tolerance;
  j["undefined_by_gl"] = d.undefined_by_gl;
  j["z_rounding_by_reference"] = d.z_rounding_by_reference;
  j["saturated_by_reference"] = d.saturated_by_reference;
  j["facing_by_reference"] = d.facing_by_reference;
  j["clip_rotations"] = d.clip_rotations;
  for (int q = 0; q < kQuantities; ++q) {
    const QuantityStats& s = d.stats[q];
    j["quantities"][std::string(quantity_name(q))] = {
        {"max_abs", s.max_abs}, {"mean_abs", s.mean_abs()}, {"max_ulps", s.max_ulps}};
  }
  auto pair = [](const VertexPair& p) {
    return nlohmann::json{{"draw", p.draw},
                          {"token", p.item},
                          {"vertex", p.slot},
                          {"stream_index", p.stream_index},
                          {"engine", {{"window", {p.engine.window.x, p.engine.window.y, p.engine.window.z}},
                                      {"color", {p.engine.color.x, p.engine.color.y, p.engine.color.z, p.engine.color.w}}}},
                          {"reference",
                           {{"window", {p.reference.window.x, p.reference.window.y, p.reference.window.z}},
                            {"color", {p.reference.color.x, p.reference.color.y, p.reference.color.z, p.reference.color.w}}}}};
  };
  if (d.vertices) {
    j["worst_color"] = pair(d.worst_color);
    j["worst_position"] = pair(d.worst_position);
  }
  j["violations"] = d.violations;
  return j;
}

}  // namespace

void print_comparison(std::ostream& os, const SceneComparison& c) {
  os << fmt::format("scene: {} ({}x{}, {} call{}, {} frame{})\n", c.scene, c.width, c.height, c.calls,
                    c.calls == 1 ? "" : "s", c.frames, c.frames == 1 ? "" : "s");
  if (!c.renderer.empty()) {
    os << fmt::format("reference: {} | {} (driver {})\n", c.renderer, c.version, driver_name(c.driver));
    os << fmt::format("reference environment: {}", fmt::join(c.reference_env.set, " "));
    if (!c.reference_env.removed.empty())
      os << fmt::format("; inherited and not passed on: {}", fmt::join(c.reference_env.removed, ", "));
    os << "\n";
  }
  if (c.verdict == Verdict::Error && c.reference_status != ReferenceRun::Status::Ok && c.renderer.empty()) {
    os << fmt::format("result: {}: {}\n", verdict_name(c.verdict), c.reason);
    return;
  }
  for (const scenes::SceneNote& n : c.notes) os << n.str(shown_location(c, n.first)) << "\n";
  os << fmt::format("GL errors: {} calls raised one in the reference; {} calls differ", c.calls_with_errors,
                    c.error_mismatches.size());
  if (c.unmodelled_calls)
    os << fmt::format(" ({} calls of state fixedlight does not model are not compared)", c.unmodelled_calls);
  os << "\n";
  if (!c.not_comparable.empty()) os << "not comparable: " << not_comparable_summary(c) << "\n";
  os << fmt::format("vertices: {} compared ({} with an undefined reference colour)\n", c.float_diff.vertices,
                    c.float_diff.stale_colors);
  print_diff(os, "float", c.float_diff);
  print_diff(os, "spec", c.spec_diff);
  if (c.driver == Driver::Llvmpipe) {
    os << "  float mode with llvmpipe's program arithmetic (z-first dot products, lp_build_pow), as the pixels use it:\n";
    print_diff(os, "lp", c.llvmpipe_diff);
  }
  if (c.float_sums.measured) {
    os << fmt::format("colour sums (front primary + secondary, from a GL_FLOAT buffer): {} vertices, {} not drawn by the reference\n",
                      c.float_sums.vertices, c.float_sums.missing);
    print_sums(os, "float", c.float_sums);
    print_sums(os, "spec", c.spec_sums);
  }
  if (c.driver == Driver::Llvmpipe) {
    os << fmt::format("pixels: {} frames (reference {})\n", c.engine_frames, c.reference_frames);
  } else {
    os << "pixels: not compared (the rasterizer reproduces llvmpipe, not softpipe)\n";
  }
  for (const PixelDiff& p : c.pixels) {
    if (!p.comparable()) {
      os << fmt::format("  frame {}: not comparable: {} (its pixels are not held to the bounds)\n", p.frame,
                        p.not_comparable);
      continue;
    }
    os << fmt::format("  frame {}: {} pixels, {:.4f}% identical, {:.4f}% within 1 LSB, max diff r/g/b/a {}/{}/{}/{}, "
                      "coverage mismatches {:.4f}%\n",
                      p.frame, p.pixels, 100.0 * p.identical_share(), 100.0 * p.within_one_share(), p.max_diff[0],
                      p.max_diff[1], p.max_diff[2], p.max_diff[3], 100.0 * p.coverage_share());
    if (p.max_lsb() > 0)
      os << fmt::format("    worst pixel ({}, {}): engine ({}, {}, {}, {}) reference ({}, {}, {}, {})\n", p.worst_x,
                        p.worst_y, p.worst_engine[0], p.worst_engine[1], p.worst_engine[2], p.worst_engine[3],
                        p.worst_reference[0], p.worst_reference[1], p.worst_reference[2], p.worst_reference[3]);
    if (p.has_depth)
      os << fmt::format("    depth: {:.4f}% identical, max diff {} steps{}\n", 100.0 * p.depth_identical_share(),
                        p.max_depth_diff,
                        p.max_depth_diff ? fmt::format(" at ({}, {}): engine {:#08x} reference {:#08x}", p.worst_depth_x,
                                                       p.worst_depth_y, p.worst_depth_engine, p.worst_depth_reference)
                                         : std::string());
  }
  bool attributed_heading = false;
  for (const Attribution& a : c.attributions) {
    if (a.pair.color_error <= 0.0 || (!a.attributed && a.note.empty())) continue;
    if (!attributed_heading) os << "why the worst vertices differ (float mode; the engine's colour split into terms):\n";
    attributed_heading = true;
    const auto& e = a.pair.engine.color;
    const auto& r = a.pair.reference.color;
    os << fmt::format("  stream index {}: engine ({:.7g}, {:.7g}, {:.7g}, {:.7g}) reference ({:.7g}, {:.7g}, {:.7g}, {:.7g})\n",
                      a.pair.stream_index, e.x, e.y, e.z, e.w, r.x, r.y, r.z, r.w);
    os << "    " << (a.attributed ? a.explanation : a.note) << "\n";
  }
  if (c.defect)
    os << fmt::format("known reference defect {}: {} ({})\n",
                      c.defect_by_signature   ? "recognised by its signature"
                      : c.defect_by_behaviour ? "recognised by its behaviour"
                                              : "listed for this scene",
                      c.defect->id,
                      c.defect->title);
  if (c.second_defect)
    os << fmt::format("known reference defect recognised with it: {} ({})\n", c.second_defect->id,
                      c.second_defect->title);
  if (c.third_defect)
    os << fmt::format("known reference defect recognised with it: {} ({})\n", c.third_defect->id, c.third_defect->title);
  if (c.fourth_defect)
    os << fmt::format("known reference defect recognised with it: {} ({})\n", c.fourth_defect->id, c.fourth_defect->title);
  os << fmt::format("result: {}: {}\n", verdict_name(c.verdict), c.reason);
}

nlohmann::json comparison_json(const SceneComparison& c) {
  nlohmann::json j;
  j["scene"] = c.scene;
  j["width"] = c.width;
  j["height"] = c.height;
  j["calls"] = c.calls;
  j["frames"] = c.frames;
  j["driver"] = driver_name(c.driver);
  j["renderer"] = c.renderer;
  j["reference_environment"] = {{"set", c.reference_env.set}, {"removed", c.reference_env.removed}};
  j["version"] = c.version;
  j["reference_seconds"] = c.reference_seconds;
  j["engine_seconds"] = c.engine_seconds;
  j["verdict"] = verdict_name(c.verdict);
  j["reason"] = c.reason;
  const ComparisonFigures fig = figures(c);
  j["summary"] = {{"vertices", fig.vertices},
                  {"max_vertex_error", fig.max_vertex_error},
                  {"max_vertex_ulps", fig.max_vertex_ulps},
                  {"pixels", fig.pixels},
                  {"identical_pixels", fig.identical_pixels},
                  {"identical_share", fig.identical_share()},
                  {"max_lsb", fig.max_lsb}};
  j["calls_with_errors"] = c.calls_with_errors;
  j["error_mismatches"] = nlohmann::json::array();
  for (const ErrorMismatch& m : c.error_mismatches)
    j["error_mismatches"].push_back(
        {{"call", m.call}, {"engine", gl_error_name(m.engine)}, {"reference", gl_error_name(m.reference)}});
  if (c.verdict != Verdict::Error || !c.renderer.empty()) {
    j["vertex_diff"]["float"] = stats_json(c.float_diff);
    j["vertex_diff"]["spec"] = stats_json(c.spec_diff);
    if (c.driver == Driver::Llvmpipe) j["vertex_diff"]["float_llvmpipe_program"] = stats_json(c.llvmpipe_diff);
    if (c.float_sums.measured) {
      j["color_sums"]["float"] = sums_json(c.float_sums);
      j["color_sums"]["spec"] = sums_json(c.spec_sums);
    }
  }
  j["engine_frames"] = c.engine_frames;
  j["reference_frames"] = c.reference_frames;
  j["pixels"] = nlohmann::json::array();
  for (const PixelDiff& p : c.pixels) {
    nlohmann::json f{{"frame", p.frame},
                     {"pixels", p.pixels},
                     {"identical", p.identical},
                     {"within_one_lsb", p.within_one},
                     {"identical_share", p.identical_share()},
                     {"max_diff", {p.max_diff[0], p.max_diff[1], p.max_diff[2], p.max_diff[3]}},
                     {"coverage_mismatches", p.coverage_mismatches},
                     {"coverage_mismatch_share", p.coverage_share()},
                     {"worst", {{"x", p.worst_x}, {"y", p.worst_y},
                                {"engine", {p.worst_engine[0], p.worst_engine[1], p.worst_engine[2], p.worst_engine[3]}},
                                {"reference", {p.worst_reference[0], p.worst_reference[1], p.worst_reference[2], p.worst_reference[3]}}}},
                     {"pass", p.pass()},
                     {"comparable", p.comparable()}};
    if (!p.comparable()) f["not_comparable"] = p.not_comparable;
    if (p.has_depth)
      f["depth"] = {{"identical", p.depth_identical}, {"identical_share", p.depth_identical_share()},
                    {"max_diff", p.max_depth_diff}, {"worst", {{"x", p.worst_depth_x}, {"y", p.worst_depth_y},
                                                                {"engine", p.worst_depth_engine},
                                                                {"reference", p.worst_depth_reference}}}};
    j["pixels"].push_back(f);
  }
  if (c.defect) {
    j["known_defect"] = c.defect->id;
    j["known_defect_by"] = c.defect_by_signature ? "signature" : c.defect_by_behaviour ? "behaviour" : "scene list";
    if (c.second_defect) j["second_known_defect"] = c.second_defect->id;
    if (c.third_defect) j["third_known_defect"] = c.third_defect->id;
    if (c.fourth_defect) j["fourth_known_defect"] = c.fourth_defect->id;
  }
  j["not_comparable"] = nlohmann::json::array();
  for (const auto& nc : c.not_comparable)
    j["not_comparable"].push_back({{"frame", nc.frame}, {"uses", nc.uses}, {"vertices", nc.vertices}});
  j["unmodelled_calls"] = c.unmodelled_calls;
  j["notes"] = nlohmann::json::array();
  for (const scenes::SceneNote& n : c.notes)
    j["notes"].push_back({{"kind", n.kind}, {"names", n.names}, {"count", n.count}, {"first", shown_location(c, n.first)},
                          {"why", n.why}});
  j["lighting_keys"] = nlohmann::json::array();
  for (const auto& [key, draws] : c.lighting_keys) j["lighting_keys"].push_back({{"key", key}, {"draws", draws}});
  j["last_lighting_state"] = c.last_lighting_state;
  j["attributions"] = nlohmann::json::array();
  for (const Attribution& a : c.attributions) j["attributions"].push_back(attribution_json(a));
  return j;
}

std::vector<std::filesystem::path> write_comparison_report(const std::filesystem::path& dir, const SceneComparison& c) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the report folder: " + ec.message());
  std::vector<std::filesystem::path> written;
  auto file = [&](const std::string& name) { return written.emplace_back(dir / name); };
  std::ostringstream text;
  print_comparison(text, c);
  write_file_atomically(file("comparison.txt"), text.str());
  write_file_atomically(file("comparison.json"), json_text(comparison_json(c)));
  // A scene made from a program or a trace goes with the report: it is what was compared.
  if (!c.scene_file.empty() && c.scene_file != c.scene) {
    std::ifstream in(c.scene_file, std::ios::binary);
    std::stringstream scene;
    scene << in.rdbuf();
    if (in) write_file_atomically(file("scene.scn"), scene.str());
  }
  const std::size_t frames = std::max(c.engine_images.size(), c.reference_images.size());
  for (std::size_t k = 0; k < frames; ++k) {
    if (k < c.reference_images.size())
      write_png(file(fmt::format("frame-{}-reference.png", k)), to_rgba8_image(c.reference_images[k]));
    if (k < c.engine_images.size()) write_png(file(fmt::format("frame-{}-engine.png", k)), to_rgba8_image(c.engine_images[k]));
    if (k < c.pixels.size() && k < c.engine_images.size() && k < c.reference_images.size()) {
      const Rgba8Image heat = difference_heatmap(c.engine_images[k], c.reference_images[k]);
      if (heat.width == 0) continue;  // sizes differ: the diff said so
      write_png(file(fmt::format("frame-{}-heatmap.png", k)), heat);
      write_exr(file(fmt::format("frame-{}-difference.exr", k)), signed_difference(c.engine_images[k], c.reference_images[k]));
    }
  }
  return written;
}

}  // namespace fl::conformance
