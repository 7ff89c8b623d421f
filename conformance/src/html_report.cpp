// The report's HTML page (runner.h html_report): one static file, its style and its one small
// script inline, pictures by relative path inside the report folder. Nothing is fetched from
// anywhere else, so the folder can be archived by CI and opened from disk.
#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "fixedlight/conformance/runner.h"
#include "markup.h"

namespace fl::conformance {
namespace {

std::string h(std::string_view text) { return escaped_markup(text); }

std::string css_class(Verdict v) {
  switch (v) {
    case Verdict::Pass: return "pass";
    case Verdict::Fail: return "fail";
    case Verdict::KnownDefect: return "defect";
    case Verdict::Error: return "error";
  }
  return "error";
}

std::string anchor(const SceneComparison& c) { return "c-" + report_folder_name(c); }

template <class V>
std::string rgba(const V& c) {
  return fmt::format("({:.7g}, {:.7g}, {:.7g}, {:.7g})", c.x, c.y, c.z, c.w);
}
std::string rgb(const Vec3d& c) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", c.x, c.y, c.z); }
std::string bytes4(const uint8_t* c) { return fmt::format("({}, {}, {}, {})", c[0], c[1], c[2], c[3]); }

constexpr std::string_view kStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; color: #222; background: #fff; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #ddd; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.pass td.status { color: #176b1d; }
tr.fail td.status, tr.error td.status { color: #b00020; font-weight: bold; }
tr.defect td.status { color: #8a5a00; }
.badge { display: inline-block; padding: 0 0.5em; border-radius: 0.6em; color: #fff; }
.badge.pass { background: #2e7d32; } .badge.fail, .badge.error { background: #c62828; }
.badge.defect { background: #b26a00; }
section.comparison { border-top: 1px solid #ddd; padding-top: 0.5em; margin-top: 1em; }
figure { display: inline-block; margin: 0 0.8em 0.5em 0; }
figure img { image-rendering: pixelated; border: 1px solid #999; background: #000; }
figcaption { font-size: 0.85em; color: #555; }
pre { background: #f7f7f7; padding: 0.4em; overflow-x: auto; }
.why { font-weight: 600; }
#render-check { padding: 0.3em 0.6em; margin: 0.5em 0; }
#render-check.bad { background: #ffe0e0; }
)";

// Counts the pictures that loaded and the table's rows, shows it on the page and leaves it in
// data attributes (what the browser test reads).
constexpr std::string_view kScript = R"(
window.addEventListener('load', function () {
  var images = Array.prototype.slice.call(document.images);
  var ok = images.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
  var rows = document.querySelectorAll('#summary tbody tr').length;
  var check = document.getElementById('render-check');
  check.dataset.images = images.length;
  check.dataset.imagesLoaded = ok;
  check.dataset.summaryRows = rows;
  check.dataset.done = 'yes';
  check.textContent = ok + ' of ' + images.length + ' pictures loaded; ' + rows + ' comparisons in the summary.';
  if (ok !== images.length) check.className = 'bad';
});
)";

void frames_html(std::string& out, const SceneComparison& c, const std::filesystem::path& dir) {
  const std::string folder = "scenes/" + report_folder_name(c);
  // Small frames are shown enlarged, pixel for pixel.
  const int scale = c.width > 0 ? std::max(1, std::min(4, 256 / std::max(1, c.width))) : 1;
  for (std::size_t k = 0;; ++k) {
    const std::string ref = fmt::format("{}/frame-{}-reference.png", folder, k);
    const std::string eng = fmt::format("{}/frame-{}-engine.png", folder, k);
    const std::string heat = fmt::format("{}/frame-{}-heatmap.png", folder, k);
    const bool has_ref = std::filesystem::exists(dir / ref), has_eng = std::filesystem::exists(dir / eng);
    if (!has_ref && !has_eng) break;
    out += fmt::format("<div class=\"frame\"><h4>Frame {}</h4>\n", k);
    auto figure = [&](const std::string& src, const char* caption) {
      out += fmt::format("<figure><img src=\"{}\" alt=\"{}, frame {}\" width=\"{}\" height=\"{}\"><figcaption>{}</figcaption></figure>\n",
                         h(src), caption, k, c.width * scale, c.height * scale, caption);
    };
    if (has_ref) figure(ref, "OSMesa (reference)");
    if (has_eng) figure(eng, "fixedlight (ours)");
    if (std::filesystem::exists(dir / heat)) figure(heat, "difference heatmap");
    if (k < c.pixels.size() && !c.pixels[k].comparable()) {
      out += fmt::format("<p class=\"not-comparable\">Not comparable: {} (the engine does not model it; the "
                         "pixels of this frame are shown, not held to the bounds).</p>\n",
                         h(c.pixels[k].not_comparable));
    } else if (k < c.pixels.size()) {
      const PixelDiff& p = c.pixels[k];
      out += fmt::format("<p>{} pixels: {:.4f}% identical, {:.4f}% within 1 LSB, max difference r/g/b/a {}/{}/{}/{} LSB, "
                         "coverage mismatches {:.4f}%.",
                         p.pixels, 100.0 * p.identical_share(), 100.0 * p.within_one_share(), p.max_diff[0],
                         p.max_diff[1], p.max_diff[2], p.max_diff[3], 100.0 * p.coverage_share());
      if (p.max_lsb() > 0)
        out += fmt::format(" Worst pixel at ({}, {}) (window coordinates, y up): ours {}, OSMesa {}.", p.worst_x,
                           p.worst_y, bytes4(p.worst_engine), bytes4(p.worst_reference));
      if (p.has_depth) {
        out += fmt::format(" Depth: {:.4f}% identical, max difference {} steps", 100.0 * p.depth_identical_share(),
                           p.max_depth_diff);
        if (p.max_depth_diff)
          out += fmt::format(" at ({}, {}): ours {:#08x}, OSMesa {:#08x}", p.worst_depth_x, p.worst_depth_y,
                             p.worst_depth_engine, p.worst_depth_reference);
        out += ".";
      }
      out += "</p>\n";
    } else if (c.driver == Driver::Softpipe) {
      out += "<p>Pixels are not compared under softpipe: the rasterizer reproduces llvmpipe's rules.</p>\n";
    }
    out += "</div>\n";
  }
}

void terms_html(std::string& out, const Attribution& a) {
  const lighting::VertexTerms& t = a.terms;
  out += "<details><summary>our colour, term by term</summary>\n<table class=\"terms\"><tr><th>term</th><th>rgb</th>"
         "<th>factors</th></tr>\n";
  out += fmt::format("<tr><td>emission</td><td>{}</td><td></td></tr>\n", rgb(t.emission));
  out += fmt::format("<tr><td>scene ambient</td><td>{}</td><td></td></tr>\n", rgb(t.scene_ambient));
  for (int i = 0; i < t.lights; ++i) {
    const lighting::LightTerms& l = t.light[i];
    const std::string factors = fmt::format("attenuation {:.6g}, spot {:.6g}, n.VP {:.6g}, n.h {:.6g}, (n.h)^s {:.6g}",
                                            l.attenuation, l.spot_factor, l.n_dot_vp, l.n_dot_h, l.specular_factor);
    out += fmt::format("<tr><td>light {} ambient</td><td>{}</td><td rowspan=\"3\">{}</td></tr>\n", l.light,
                       rgb(l.ambient), h(factors));
    out += fmt::format("<tr><td>light {} diffuse</td><td>{}</td></tr>\n", l.light, rgb(l.diffuse));
    out += fmt::format("<tr><td>light {} specular{}</td><td>{}</td></tr>\n", l.light,
                       t.separate_specular ? " (secondary colour)" : "", rgb(l.specular));
  }
  out += fmt::format("<tr><th>sum ({} face)</th><td>{}</td><td>alpha {:.6g}: the diffuse material alpha</td></tr>\n",
                     t.face == lighting::kFront ? "front" : "back", rgba(a.unclamped), t.alpha);
  out += "</table>\n";
  if (!a.candidates.empty()) {
    out += "<table class=\"candidates\"><tr><th>if OSMesa changed only</th><th>scale</th><th>unexplained</th><th>meaning</th></tr>\n";
    for (const TermCandidate& k : a.candidates)
      out += fmt::format("<tr><td>{}</td><td class=\"num\">{:+.6g}</td><td class=\"num\">{:.3g}</td><td>{}</td></tr>\n",
                         h(k.term), k.scale, k.residual, h(k.meaning));
    out += "</table>\n";
  }
  if (!a.state.empty()) {
    out += "<p>The lighting state of this vertex's draw:</p><pre>";
    for (const std::string& line : a.state) out += h(line) + "\n";
    out += "</pre>\n";
  }
  out += "</details>\n";
}

void vertices_html(std::string& out, const SceneComparison& c) {
  const VertexDiff& d = c.float_diff;
  out += fmt::format("<h4>Vertices</h4><p>{} vertices compared (float mode), {} outside tolerance; largest colour "
                     "difference {:.4g} ({:.0f} ulps); spec mode: {} outside tolerance.</p>\n",
                     d.vertices, d.out_of_tolerance, figures(c).max_vertex_error, figures(c).max_vertex_ulps,
                     c.spec_diff.out_of_tolerance);
  if (!d.structure_ok) out += "<p class=\"why\">The feedback differs in structure: " + h(d.structure_message) + "</p>\n";
  if (c.attributions.empty()) return;
  out += "<table class=\"worst\"><tr><th>stream index</th><th>draw</th><th>ours (rgba)</th><th>OSMesa (rgba)</th>"
         "<th>difference</th><th>ulps</th><th>why</th></tr>\n";
  for (const Attribution& a : c.attributions) {
    out += fmt::format("<tr><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td>{}</td>"
                       "<td class=\"num\">{:.4g}</td><td class=\"num\">{:.0f}</td><td><span class=\"why\">{}</span>",
                       a.pair.stream_index, a.pair.draw, rgba(a.pair.engine.color), rgba(a.pair.reference.color),
                       a.pair.color_error, a.pair.color_ulps, h(a.attributed ? a.explanation : a.note));
    if (a.attributed && !a.note.empty()) out += " <small>(" + h(a.note) + ")</small>";
    if (a.attributed) terms_html(out, a);
    out += "</td></tr>\n";
  }
  out += "</table>\n";
}

void state_html(std::string& out, const SceneComparison& c) {
  if (c.lighting_keys.empty()) return;
  out += "<h4>GL state</h4><p>The lighting states its draws ran with:</p><ul>\n";
  for (const auto& [key, draws] : c.lighting_keys)
    out += fmt::format("<li><code>{}</code>: {} draw{}</li>\n", h(key), draws, draws == 1 ? "" : "s");
  out += "</ul>\n";
  if (!c.last_lighting_state.empty()) {
    out += "<p>The full lighting state of its last lit draw:</p><pre>";
    for (const std::string& line : c.last_lighting_state) out += h(line) + "\n";
    out += "</pre>\n";
  }
}

}  // namespace

std::string html_report(const RunSummary& s, const std::filesystem::path& dir) {
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<title>fixedlight conformance report</title>\n<style>";
  out += kStyle;
  out += "</style>\n</head>\n<body>\n<h1>fixedlight conformance report</h1>\n";
  std::string renderers;
  for (const SceneComparison& c : s.results)
    if (!c.renderer.empty() && renderers.find(c.renderer) == std::string::npos)
      renderers += (renderers.empty() ? "" : "; ") + c.renderer + " (" + c.version + ")";
  out += fmt::format("<p>{} comparisons: <span class=\"badge pass\">{} pass</span> <span class=\"badge defect\">{} "
                     "known reference defects</span> <span class=\"badge fail\">{} fail</span> <span class=\"badge "
                     "error\">{} errors</span></p>\n<p>Reference: {}</p>\n",
                     s.results.size(), s.passed, s.known_defects, s.failed, s.errors, h(renderers));
  out += "<div id=\"render-check\">(pictures not checked: scripts are off)</div>\n";

  out += "<h2>Summary</h2>\n<table id=\"summary\"><thead><tr><th>scene</th><th>driver</th><th>vertices</th>"
         "<th>pixels</th><th>max vertex error</th><th>identical pixels</th><th>max LSB</th><th>status</th></tr></thead>\n<tbody>\n";
  for (const SceneComparison& c : s.results) {
    const ComparisonFigures f = figures(c);
    out += fmt::format("<tr class=\"{}\"><td><a href=\"#{}\">{}</a></td><td>{}</td><td class=\"num\">{}</td>"
                       "<td class=\"num\">{}</td><td class=\"num\">{:.3e}</td><td class=\"num\">{}</td>"
                       "<td class=\"num\">{}</td><td class=\"status\">{}</td></tr>\n",
                       css_class(c.verdict), h(anchor(c)), h(c.scene_name), driver_name(c.driver), f.vertices, f.pixels,
                       f.max_vertex_error,
                       f.pixels_compared() ? fmt::format("{:.4f}%", 100.0 * f.identical_share()) : "-",
                       f.pixels_compared() ? fmt::format("{}", f.max_lsb) : "-", h(status_text(c)));
  }
  out += "</tbody></table>\n";

  out += "<h2>Failures and errors</h2>\n";
  bool any = false;
  for (const SceneComparison& c : s.results) {
    if (c.verdict != Verdict::Fail && c.verdict != Verdict::Error) continue;
    if (!any) out += "<ul>\n";
    any = true;
    out += fmt::format("<li><a href=\"#{}\">{} ({})</a>: {}</li>\n", h(anchor(c)), h(c.scene_name), driver_name(c.driver),
                       h(c.reason));
  }
  out += any ? "</ul>\n" : "<p>None.</p>\n";

  // Known reference defects, apart from failures: each once, with what it is and where it shows.
  out += "<h2>Known reference defects</h2>\n";
  std::map<std::string, std::vector<const SceneComparison*>> by_defect;
  std::vector<const KnownDefect*> order;
  for (const SceneComparison& c : s.results) {
    if (c.verdict != Verdict::KnownDefect || !c.defect) continue;
    if (!by_defect.count(c.defect->id)) order.push_back(c.defect);
    by_defect[c.defect->id].push_back(&c);
  }
  if (order.empty()) out += "<p>None shown in this run.</p>\n";
  else out += "<table id=\"defects\"><tr><th>defect</th><th>shown by</th><th>the GL spec says</th><th>Mesa does</th><th>measured</th></tr>\n";
  for (const KnownDefect* d : order) {
    std::string shown;
    for (const SceneComparison* c : by_defect[d->id])
      shown += fmt::format("<a href=\"#{}\">{} ({})</a><br>", h(anchor(*c)), h(c->scene_name), driver_name(c->driver));
    std::string versions;
    for (const std::string& v : d->mesa_versions) versions += (versions.empty() ? "Mesa " : ", ") + v;
    out += fmt::format("<tr><td><b>{}</b><br>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", h(d->id),
                       h(d->title), shown, h(d->spec), h(d->mesa), h(versions));
  }
  if (!order.empty()) out += "</table>\n";

  out += "<h2>Comparisons</h2>\n";
  for (const SceneComparison& c : s.results) {
    out += fmt::format("<section class=\"comparison\" id=\"{}\">\n<h3>{} ({}) <span class=\"badge {}\">{}</span></h3>\n",
                       h(anchor(c)), h(c.scene_name), driver_name(c.driver), css_class(c.verdict),
                       h(verdict_name(c.verdict)));
    out += "<p class=\"why\">" + h(c.reason) + "</p>\n";
    out += fmt::format("<p><code>{}</code>: window {}x{}, {} calls, {} frames; reference {:.2f} s, engine {:.2f} s.",
                       h(c.scene), c.width, c.height, c.calls, c.frames, c.reference_seconds, c.engine_seconds);
    out += "</p>\n";
    if (c.defect)
      out += std::string(c.defect_by_signature   ? "<p>Known reference defect recognised by its signature: <b>"
                         : c.defect_by_behaviour ? "<p>Known reference defect recognised by its behaviour: <b>"
                                                 : "<p>Listed known reference defect: <b>") +
             h(c.defect->id) + "</b>, " + h(c.defect->title) + "</p>\n";
    for (const KnownDefect* more : {c.second_defect, c.third_defect, c.fourth_defect})
      if (more)
        out += "<p>Known reference defect recognised with it: <b>" + h(more->id) + "</b>, " + h(more->title) + "</p>\n";
    if (!c.notes.empty()) {
      out += "<ul class=\"notes\">\n";
      for (const scenes::SceneNote& n : c.notes) out += "<li>" + h(n.str(shown_location(c, n.first))) + "</li>\n";
      out += "</ul>\n";
    }
    frames_html(out, c, dir);
    vertices_html(out, c);
    state_html(out, c);
    out += "</section>\n";
  }
  out += "<script>";
  out += kScript;
  out += "</script>\n</body>\n</html>\n";
  return out;
}

}  // namespace fl::conformance
