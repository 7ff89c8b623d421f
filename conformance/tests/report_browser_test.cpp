// The HTML report in a real browser: headless Chromium (Debian's package, installed by
// tools/setup.sh) loads the page from disk; the page's own check counts the pictures that
// decoded and the summary's rows, and the test reads them from the DOM Chromium dumps. A
// screenshot is kept as test output: build/conformance/report-browser-test/screenshot.png.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>

#include "fixedlight/conformance/image_io.h"
#include "fixedlight/conformance/runner.h"

namespace fc = fl::conformance;
namespace fs = std::filesystem;

namespace {

std::string run_capture(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), pipe)) > 0;) out.append(buf.data(), n);
  pclose(pipe);
  return out;
}

std::string chromium() {
  if (const char* c = std::getenv("FL_CHROMIUM")) return c;
  for (const char* candidate : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(candidate)) return candidate;
  return "";
}

std::string attribute(const std::string& dom, const std::string& name) {
  const std::regex re("<div id=\"render-check\"[^>]*\\s" + name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(dom, m, re) ? m[1].str() : std::string();
}

}  // namespace

TEST_CASE("the HTML report renders in headless Chromium: table and every picture", "[conformance][report][browser]") {
  const std::string browser = chromium();
  INFO("Chromium is not installed: tools/setup.sh installs it (Debian package chromium)");
  REQUIRE(!browser.empty());

  const fs::path dir = fs::absolute("report-browser-test");
  fs::remove_all(dir);
  // A pass, a known reference defect and a scene of several frames, under both drivers.
  const std::vector<fs::path> scenes{fs::path(FL_CORPUS_DIR) / "lecture_light.scn",
                                     fs::path(FL_CORPUS_DIR) / "defect_spot_cone_edge.scn",
                                     fs::path(FL_CORPUS_DIR) / "user_spin_frames.scn"};
  fc::RunnerOptions o;
  o.drivers = {fc::Driver::Llvmpipe, fc::Driver::Softpipe};
  o.jobs = 2;
  o.report_dir = dir;
  const fc::RunSummary s = fc::run_scenes(scenes, o);
  REQUIRE(s.ok());
  fc::write_report(dir, s);
  const fs::path page = dir / "index.html";
  REQUIRE(fs::exists(page));

  const std::string profile = (dir / "chromium-profile").string();
  const std::string common = fmt::format(
      "timeout 120 '{}' --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir='{}' "
      "--virtual-time-budget=15000",
      browser, profile);
  const std::string dom = run_capture(fmt::format("{} --dump-dom 'file://{}' 2>/dev/null", common, page.string()));
  INFO("DOM begins: " << dom.substr(0, 300));
  REQUIRE(attribute(dom, "data-done") == "yes");
  CHECK(attribute(dom, "data-summary-rows") == std::to_string(s.results.size()));
  const int images = std::atoi(attribute(dom, "data-images").c_str());
  const int loaded = std::atoi(attribute(dom, "data-images-loaded").c_str());
  // Every comparison shows its frames: reference and ours, and under llvmpipe the heatmap.
  std::size_t expected = 0;
  for (const fc::SceneComparison& c : s.results) expected += c.frames * (c.driver == fc::Driver::Llvmpipe ? 3 : 2);
  CHECK(images == int(expected));
  CHECK(loaded == images);
  // The summary table's cells, as the browser parsed them.
  CHECK(dom.find("<table id=\"summary\">") != std::string::npos);
  CHECK(dom.find("defect_spot_cone_edge.scn") != std::string::npos);
  CHECK(dom.find("known reference defect") != std::string::npos);

  const fs::path shot = dir / "screenshot.png";
  run_capture(fmt::format("{} --hide-scrollbars --window-size=1300,2400 --screenshot='{}' 'file://{}' 2>/dev/null",
                          common, shot.string(), page.string()));
  REQUIRE(fs::exists(shot));
  const fc::Rgba8Image img = fc::read_png(shot);
  CHECK(img.width == 1300);
  CHECK(img.height == 2400);
  // Not a blank page: text, tables and the frames' dark backgrounds.
  std::size_t dark = 0;
  for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4) dark += img.rgba[i] < 64 && img.rgba[i + 1] < 64 && img.rgba[i + 2] < 64;
  CHECK(dark > std::size_t(img.width) * img.height / 100);
  std::cout << "report screenshot: " << shot.string() << " (" << loaded << " of " << images << " pictures loaded)\n";
}
