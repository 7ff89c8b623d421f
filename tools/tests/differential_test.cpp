// The random scene generator and the delta-debugging minimiser of `fixedlight random`.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "differential.h"
#include "fixedlight/scenes/parser.h"

namespace ft = fl::tools;
namespace fs = std::filesystem;

TEST_CASE("random scenes: the same seed gives the same scene, other seeds other scenes", "[tools][random]") {
  CHECK(ft::generate_scene(7) == ft::generate_scene(7));
  std::set<std::string> distinct;
  for (uint64_t seed = 1; seed <= 50; ++seed) distinct.insert(ft::generate_scene(seed));
  CHECK(distinct.size() == 50);
}

TEST_CASE("random scenes: neighbouring seeds give unrelated scenes", "[tools][random]") {
  // A generator whose stream for seed N + 1 is seed N's shifted by one draw repeats many of its
  // drawn values from seed to seed; independent streams share almost none (only the statements
  // with random decimals are counted, not the fixed boilerplate).
  auto lines = [](uint64_t seed) {
    std::set<std::string> out;
    std::istringstream in(ft::generate_scene(seed));
    for (std::string l; std::getline(in, l);)
      if (l.find_first_of("123456789") != std::string::npos && l.find('.') != std::string::npos) out.insert(l);
    return out;
  };
  double shared = 0.0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const auto a = lines(seed), b = lines(seed + 1);
    std::size_t common = 0;
    for (const std::string& l : a) common += b.count(l);
    shared += double(common) / double(std::min(a.size(), b.size()));
  }
  shared /= 40.0;
  INFO("mean share of a scene's lines found in the next seed's: " << shared);
  CHECK(shared < 0.13);  // measured: 0.095 here; 0.176 with the shifted streams
}

TEST_CASE("random scenes are valid scenes that draw and light", "[tools][random]") {
  const fs::path dir = fs::temp_directory_path() / ("fixedlight-random-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::size_t lit = 0, arrays = 0, shapes = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const std::string text = ft::generate_scene(seed);
    const fs::path file = dir / ("seed-" + std::to_string(seed) + ".scn");
    std::ofstream(file) << text;
    INFO("seed " << seed);
    const fl::scenes::Scene scene = fl::scenes::load_scene(file);  // throws on a parse error
    CHECK_FALSE(scene.frame_ends.empty());
    lit += text.find("glEnable(GL_LIGHTING);") != std::string::npos;
    arrays += text.find("glDrawElements(") != std::string::npos || text.find("glDrawArrays(") != std::string::npos;
    shapes += text.find("glutSolid") != std::string::npos || text.find("glutWire") != std::string::npos;
  }
  // Every kind of input is exercised across the seeds.
  CHECK(lit > 120);
  CHECK(arrays > 60);
  CHECK(shapes > 30);
  fs::remove_all(dir);
}

TEST_CASE("the minimiser keeps exactly the statements a failure needs", "[tools][random]") {
  std::vector<std::string> lines;
  for (int i = 0; i < 40; ++i) lines.push_back("line " + std::to_string(i) + ";");
  std::vector<bool> fixed(lines.size(), false);
  fixed[0] = true;  // the header stays
  // "Fails" while lines 7, 23 and 31 are all present.
  auto fails = [](const std::vector<std::string>& c) {
    int found = 0;
    for (const std::string& l : c) found += l == "line 7;" || l == "line 23;" || l == "line 31;";
    return found == 3;
  };
  const auto cut = ft::minimise_lines(lines, fixed, fails);
  CHECK(cut == std::vector<std::string>{"line 0;", "line 7;", "line 23;", "line 31;"});
  // A budget stops it early with a still-failing subset.
  int calls = 0;
  const auto early = ft::minimise_lines(lines, fixed, [&](const std::vector<std::string>& c) { return ++calls, fails(c); }, 3);
  CHECK(calls <= 3);
  CHECK(fails(early));
}

TEST_CASE("the minimiser removes a glBegin/glEnd block whole and keeps the scene balanced", "[tools][random]") {
  // An empty primitive and a primitive of three vertices, among statements; the failure needs
  // "glLight x;" and the second vertex only, inside a balanced primitive.
  const std::vector<std::string> lines{"glutInitWindowSize(8, 8);", "glEnable(a);", "glBegin(GL_POINTS);",
                                       "glEnd();", "glLight x;", "glBegin(GL_LINES);", "glVertex v1;",
                                       "glVertex v2;", "glVertex v3;", "glEnd();", "glDisable(b);"};
  std::vector<bool> fixed(lines.size(), false);
  fixed[0] = true;
  auto fails = [&](const std::vector<std::string>& c) {
    if (!ft::balanced(c)) return false;
    const bool light = std::find(c.begin(), c.end(), "glLight x;") != c.end();
    const bool vertex = std::find(c.begin(), c.end(), "glVertex v2;") != c.end();
    return light && vertex;
  };
  const auto cut = ft::minimise_lines(lines, fixed, fails);
  CHECK(cut == std::vector<std::string>{"glutInitWindowSize(8, 8);", "glLight x;", "glBegin(GL_LINES);",
                                        "glVertex v2;", "glEnd();"});
}
