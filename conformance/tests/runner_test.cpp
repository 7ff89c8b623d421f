// The runner's CI outputs: shards and JUnit XML, on hand-made results (no OSMesa).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "fixedlight/conformance/runner.h"

namespace fc = fl::conformance;

TEST_CASE("shards split the scenes deterministically, each scene in exactly one", "[conformance][runner]") {
  std::vector<std::filesystem::path> scenes;
  for (int i = 0; i < 23; ++i) scenes.push_back("s" + std::to_string(i) + ".scn");
  std::multiset<std::string> seen;
  for (int k = 1; k <= 4; ++k) {
    const auto part = fc::shard(scenes, k, 4);
    CHECK(part == fc::shard(scenes, k, 4));
    CHECK(part.size() >= 5);
    CHECK(part.size() <= 6);
    for (const auto& p : part) seen.insert(p.string());
  }
  CHECK(seen.size() == scenes.size());
  CHECK(std::set<std::string>(seen.begin(), seen.end()).size() == scenes.size());
  CHECK(fc::shard(scenes, 1, 1) == scenes);
}

TEST_CASE("JUnit XML: a case per scene for vertices and per frame for pixels", "[conformance][runner]") {
  fc::RunSummary s;
  fc::SceneComparison pass;
  pass.scene_name = "a.scn";
  pass.verdict = fc::Verdict::Pass;
  pass.pixels.resize(2);
  for (auto& p : pass.pixels) p.pixels = p.identical = p.within_one = 100;
  pass.pixels[1].frame = 1;
  fc::SceneComparison fail = pass;
  fail.scene_name = "b<&>.scn";
  fail.verdict = fc::Verdict::Fail;
  fail.reason = "frame 1: 50% \"pixels\"";
  fail.pixels[1].identical = 50;
  fc::SceneComparison error;
  error.scene_name = "c.scn";
  error.verdict = fc::Verdict::Error;
  error.reason = "reference crashed";
  s.results = {pass, fail, error};
  const std::string xml = fc::junit_xml(s);
  CHECK_THAT(xml, Catch::Contains("<testsuites tests=\"7\" failures=\"1\" errors=\"1\">"));
  CHECK_THAT(xml, Catch::Contains("name=\"a vertices\""));
  CHECK_THAT(xml, Catch::Contains("name=\"a frame 1\""));
  CHECK_THAT(xml, Catch::Contains("name=\"b&lt;&amp;&gt; frame 1\""));
  CHECK_THAT(xml, Catch::Contains("<failure message=\"50.0000% pixels identical"));
  CHECK_THAT(xml, Catch::Contains("<error message=\"reference crashed\"/>"));
  // The failing frame is reported once, on the frame, not again on the vertices.
  CHECK_THAT(xml, Catch::Contains("name=\"b&lt;&amp;&gt; vertices\" time=\"0.000\"/>"));
}

TEST_CASE("the summary table: figures per comparison, failures apart from known defects", "[conformance][runner]") {
  fc::RunSummary s;
  fc::SceneComparison pass;
  pass.scene_name = "a_long_scene_name_that_is_wider_than_forty_four_characters.scn";
  pass.verdict = fc::Verdict::Pass;
  pass.float_diff.vertices = 12;
  pass.float_diff.stats[fc::kG].max_abs = 2.5e-7;
  pass.pixels.resize(2);
  for (auto& p : pass.pixels) p.pixels = 100, p.identical = 99, p.within_one = 100, p.max_diff[2] = 1;
  fc::SceneComparison fail = pass;
  fail.scene_name = "b.scn";
  fail.verdict = fc::Verdict::Fail;
  fail.reason = "3 vertices outside tolerance";
  fc::SceneComparison defect = pass;
  defect.scene_name = "c.scn";
  defect.verdict = fc::Verdict::KnownDefect;
  defect.reason = "some-defect: explained";
  defect.pixels.clear();
  s.results = {pass, fail, defect};
  s.passed = s.failed = s.known_defects = 1;

  const fc::ComparisonFigures f = fc::figures(pass);
  CHECK(f.vertices == 12);
  CHECK(f.pixels == 200);
  CHECK(f.identical_pixels == 198);
  CHECK(f.identical_share() == Approx(0.99));
  CHECK(f.max_lsb == 1);
  CHECK(f.max_vertex_error == 2.5e-7);

  std::ostringstream os;
  fc::print_summary(os, s);
  const std::string text = os.str();
  CHECK_THAT(text, Catch::Contains("vertices    pixels  max vertex  identical  LSB  status"));
  CHECK_THAT(text, Catch::Contains(pass.scene_name + " llvmpipe        12       200   2.500e-07   99.0000%    1  pass"));
  // No pixels compared: dashes, not a made-up 100%.
  CHECK_THAT(text, Catch::Contains("-    -  known reference defect"));
  const auto failures = text.find("Failures and errors:\n  b.scn (llvmpipe): 3 vertices outside tolerance");
  const auto defects = text.find("Known reference defects (listed in conformance/known_defects.json):\n"
                                 "  c.scn (llvmpipe): some-defect: explained");
  CHECK(failures != std::string::npos);
  CHECK(defects != std::string::npos);
  CHECK(failures < defects);
  CHECK_THAT(text, Catch::Contains("3 comparisons: 1 pass, 1 known reference defects, 1 fail, 0 errors"));
}

TEST_CASE("the HTML report: self-contained, escaped, failures apart from known defects", "[conformance][runner][report]") {
  fc::RunSummary s;
  fc::SceneComparison fail;
  fail.scene_name = "b<&>.scn";
  fail.verdict = fc::Verdict::Fail;
  fail.reason = "3 vertices <outside> tolerance";
  fc::SceneComparison pass = fail;
  pass.scene_name = "a.scn";
  pass.verdict = fc::Verdict::Pass;
  pass.reason = "within tolerance";
  s.results = {pass, fail};
  s.passed = s.failed = 1;
  const std::string html = fc::html_report(s, std::filesystem::temp_directory_path() / "no-such-report");
  CHECK_THAT(html, Catch::StartsWith("<!DOCTYPE html>"));
  CHECK_THAT(html, Catch::Contains("<table id=\"summary\">"));
  CHECK_THAT(html, Catch::Contains("b&lt;&amp;&gt;.scn"));
  CHECK_THAT(html, Catch::Contains("3 vertices &lt;outside&gt; tolerance"));
  CHECK_THAT(html, Catch::Contains("<section class=\"comparison\" id=\"c-b&lt;&amp;&gt;.llvmpipe\">"));
  CHECK_THAT(html, Catch::Contains("<h2>Failures and errors</h2>\n<ul>\n<li><a href=\"#c-b&lt;&amp;&gt;.llvmpipe\">"));
  CHECK_THAT(html, Catch::Contains("<h2>Known reference defects</h2>\n<p>None shown in this run.</p>"));
  // Nothing from the network or outside the report folder.
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("src=\"/") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
}

TEST_CASE("report names: files of one name apart, programs and traces apart", "[conformance][runner][report]") {
  const fc::ReportNames n = fc::report_names({"a/x.scn", "b/x.scn", "torus.c", "torus.trace", "y.scn", "dir/y_scn",
                                              "we ird.scn"});
  CHECK(n.shown == std::vector<std::string>{"a/x.scn", "b/x.scn", "torus.c", "torus.trace", "y.scn", "y_scn",
                                            "we ird.scn"});
  CHECK(n.folders == std::vector<std::string>{"a_x", "b_x", "torus.c", "torus.trace", "y", "y_scn", "we_ird"});
  // Folder names still equal after the character rule get a number.
  const fc::ReportNames k = fc::report_names({"a b.scn", "a_b.scn"});
  CHECK(k.folders == std::vector<std::string>{"a_b", "a_b-2"});
}

TEST_CASE("a selection with no scene is an error that says where it looked", "[conformance][runner]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("fl_runner_empty_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  fs::create_directories(dir / "x.scn");  // a folder named like a scene
  { std::ofstream(dir / "sub" / "a.scn") << "glutInitWindowSize(8, 8);\n"; }
  // Folders are not searched below themselves: a folder of folders names no scene.
  CHECK_THROWS_WITH(fl::conformance::collect_scenes({dir.string()}),
                    Catch::Contains(dir.string() + ": no .scn, .c or .trace file in this folder"));
  CHECK_THROWS_WITH(fl::conformance::collect_scenes({(dir / "x.scn").string()}),
                    Catch::Contains("subfolders are not searched"));
  CHECK(fl::conformance::collect_scenes({(dir / "sub").string()}).size() == 1);
  CHECK_THROWS_WITH(fl::conformance::collect_scenes({(dir / "missing").string()}),
                    Catch::Contains("no such scene file or folder"));
  CHECK_THROWS_WITH(fl::conformance::collect_scenes({"/dev/null"}), Catch::Contains("not a regular file or a folder"));
  fs::remove_all(dir);
}

TEST_CASE("a report folder is locked against other runs and swapped in whole", "[conformance][runner][report]") {
  namespace fs = std::filesystem;
  const fs::path base = fs::temp_directory_path() / ("fl_report_folder_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base / "report");
  { std::ofstream(base / "report" / "stale.json") << "{}"; }  // a file of an earlier run
  { std::ofstream(base / "report" / ".fixedlight-report") << "a report\n"; }  // which an earlier report made
  {
    fl::conformance::ReportFolder folder(base / "report");
    // A second run on the same folder is refused while the first holds it.
    CHECK_THROWS_WITH(fl::conformance::ReportFolder(base / "report"),
                      Catch::Contains("another fixedlight run is writing this report folder"));
    { std::ofstream(folder.staging() / "summary.txt") << "new"; }
    CHECK(fs::exists(base / "report" / "stale.json"));  // the old report stays whole until the swap
    folder.commit();
  }
  CHECK(fs::exists(base / "report" / "summary.txt"));
  CHECK_FALSE(fs::exists(base / "report" / "stale.json"));
  // Only the report is left beside it (its lock removed at the end), marked as a report.
  std::size_t entries = 0;
  for (auto it = fs::directory_iterator(base); it != fs::directory_iterator(); ++it) ++entries;
  CHECK(entries == 1);
  CHECK(fs::exists(base / "report" / ".fixedlight-report"));
  // A run that does not commit leaves the old report as it was and no staging folder.
  {
    fl::conformance::ReportFolder abandoned(base / "report");
    { std::ofstream(abandoned.staging() / "half.txt") << "x"; }
  }
  CHECK(fs::exists(base / "report" / "summary.txt"));
  CHECK_FALSE(fs::exists(base / "report" / "half.txt"));
  entries = 0;
  for (auto it = fs::directory_iterator(base); it != fs::directory_iterator(); ++it) ++entries;
  CHECK(entries == 1);
  fs::remove_all(base);
}

TEST_CASE("a report never replaces a folder that is not a report, or one holding an input", "[conformance][runner][report]") {
  namespace fs = std::filesystem;
  const fs::path base = fs::temp_directory_path() / ("fl_report_refusals_" + std::to_string(::getpid()));
  fs::remove_all(base);
  // `conform corp --report corp` deleted the scenes; any folder named as the report lost its files.
  fs::create_directories(base / "precious" / "sub");
  { std::ofstream(base / "precious" / "thesis.txt") << "data"; }
  CHECK_THROWS_WITH(fl::conformance::ReportFolder(base / "precious"),
                    Catch::Contains("is not a fixedlight report folder") && Catch::Contains("would delete them"));
  CHECK_THROWS_WITH(fl::conformance::ReportFolder(base / "precious" / ".."), Catch::Contains("cannot write the report there"));
  CHECK(fs::exists(base / "precious" / "thesis.txt"));
  CHECK(fs::exists(base / "precious" / "sub"));
  // A report folder an input was put in.
  fs::create_directories(base / "old");
  { std::ofstream(base / "old" / ".fixedlight-report") << "a report\n"; }
  { std::ofstream(base / "old" / "mine.scn") << "glClear(GL_COLOR_BUFFER_BIT);\n"; }
  CHECK_THROWS_WITH(fl::conformance::ReportFolder(base / "old", {base / "old" / "mine.scn"}),
                    Catch::Contains("an input of this run"));
  CHECK(fs::exists(base / "old" / "mine.scn"));
  // An empty folder is taken; a link to a report folder is followed and stays a link.
  fs::create_directories(base / "empty");
  {
    fl::conformance::ReportFolder folder(base / "empty");
    folder.commit();
  }
  CHECK(fs::exists(base / "empty" / ".fixedlight-report"));
  fs::create_directory_symlink("empty", base / "link");
  {
    fl::conformance::ReportFolder folder(base / "link");
    { std::ofstream(folder.staging() / "summary.txt") << "through the link"; }
    folder.commit();
  }
  CHECK(fs::is_symlink(base / "link"));
  CHECK(fs::exists(base / "empty" / "summary.txt"));
  // A link or a device left inside an old report is swapped out with it, never written through.
  { std::ofstream(base / "victim.txt") << "untouched"; }
  fs::create_symlink("../victim.txt", base / "empty" / "comparison.txt");
  {
    fl::conformance::ReportFolder folder(base / "empty");
    { std::ofstream(folder.staging() / "comparison.txt") << "new"; }
    folder.commit();
  }
  std::ifstream victim(base / "victim.txt");
  std::string text;
  std::getline(victim, text);
  CHECK(text == "untouched");
  CHECK_FALSE(fs::is_symlink(base / "empty" / "comparison.txt"));
  fs::remove_all(base);
}
