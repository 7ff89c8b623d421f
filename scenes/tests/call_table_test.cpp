// The call table and the generated name table against the system headers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "call_table.h"
#include "fixedlight/scenes/parser.h"
#include "gl_names.h"

using namespace fl::scenes;
using namespace fl::scenes::detail;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs the C compiler on `source` (syntax only); returns its diagnostics, empty on success.
std::string compile_c(const std::string& source, const std::string& name) {
  const std::string dir = FL_SCENES_WORK_DIR;
  const std::string c_file = dir + "/" + name + ".c", log = dir + "/" + name + ".log";
  std::ofstream(c_file) << source;
  const std::string command = std::string(FL_C_COMPILER) +
                              " -std=c99 -pedantic-errors -fsyntax-only -Werror=incompatible-pointer-types "
                              "-Werror=implicit-function-declaration " + c_file + " > " + log + " 2>&1";
  const int rc = std::system(command.c_str());
  return rc == 0 ? std::string() : "exit " + std::to_string(rc) + ":\n" + read_file(log);
}

}  // namespace

TEST_CASE("the call table has one row per Fn, in order, named as in C", "[scenes][call-table]") {
  REQUIRE(calls().size() == static_cast<std::size_t>(Fn::Count_));
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < calls().size(); ++i) {
    const FnInfo& info = calls()[i];
    INFO(info.name);
    CHECK(info.fn == static_cast<Fn>(i));
    CHECK(fn_name(info.fn) == info.name);
    CHECK(find_call(info.name) == &info);
    CHECK(is_header_function(info.name));
    CHECK(names.insert(info.name).second);
    CHECK(info.argc <= kMaxArgs);
    int pointers = 0;
    for (std::size_t p = 0; p < info.argc; ++p) pointers += is_pointer(info.params[p].type);
    CHECK(pointers <= 1);
    if (info.reads > 0) CHECK(pointers == 1);
  }
  CHECK(fn_name(Fn::Materialfv) == "glMaterialfv");
  CHECK(fn_name(Fn::glutSolidSphere) == "glutSolidSphere");
  CHECK(fn_name(Fn::Count_) == "?");
  CHECK(find_call("glFoo") == nullptr);
}

TEST_CASE("the call table's parameter types are exactly the C prototypes", "[scenes][call-table]") {
  // Each row becomes a pointer to a function of the table's parameter types, initialised with the
  // real function: any difference from the prototypes in the headers is an incompatible pointer.
  std::string c = "#include <GL/gl.h>\n#include <GL/glut.h>\n";
  for (const FnInfo& info : calls()) {
    c += "void (*const check_" + std::string(info.name) + ")(";
    if (info.argc == 0) c += "void";
    for (std::size_t p = 0; p < info.argc; ++p) {
      if (p) c += ", ";
      c += std::string(param_spelling(info.params[p].type));
    }
    c += ") = " + std::string(info.name) + ";\n";
  }
  CHECK(compile_c(c, "call_table_prototypes") == "");
  // And the check does catch a wrong type.
  CHECK(compile_c("#include <GL/gl.h>\nvoid (*const p)(GLenum, GLenum, const GLdouble *) = glLightfv;\n",
                  "call_table_negative") != "");
}

TEST_CASE("the generated name table is sorted, unique and complete", "[scenes][gl-names]") {
  const auto macros = header_macros();
  REQUIRE(macros.size() > 5000);
  for (std::size_t i = 1; i < macros.size(); ++i) {
    INFO(macros[i].name);
    CHECK(macros[i - 1].name < macros[i].name);
  }
  const auto functions = header_functions();
  REQUIRE(functions.size() > 300);
  CHECK(std::is_sorted(functions.begin(), functions.end()));
  CHECK(std::adjacent_find(functions.begin(), functions.end()) == functions.end());

  REQUIRE(find_header_macro("GL_LIGHT0"));
  CHECK(find_header_macro("GL_LIGHT0")->value == "0x4000");
  CHECK(find_header_macro("GL_TRUE")->value == "1");
  CHECK(find_header_macro("GLUT_DEPTH")->value == "0x0010");
  CHECK(find_header_macro("GLU_FILL")->value == "100012");
  CHECK(find_header_macro("GL_NEXT_BUFFER_NV")->value == "-2");
  CHECK(find_header_macro("GLAPI")->value == "");
  CHECK(find_header_macro("FREEGLUT_LIB_PRAGMAS")->value == "");  // 0 or 1 by platform: no value
  CHECK(find_header_macro("GLUT_STROKE_ROMAN")->value == "");
  CHECK(find_header_macro("GL_LIGTH0") == nullptr);
  CHECK(is_header_function("glTexImage2D"));
  CHECK(is_header_function("gluPerspective"));
  CHECK(is_header_function("glutSwapBuffers"));
  CHECK_FALSE(is_header_function("glFoo"));

  // Every GL_/GLUT_ macro the headers define is known.
  const std::regex define(R"(^[ \t]*#[ \t]*define[ \t]+((GL|GLU|GLUT)_[A-Za-z0-9_]+))");
  std::vector<std::string> headers;
  std::stringstream list(FL_GL_NAME_HEADERS);  // the headers the table was generated from, '|'-separated
  for (std::string h; std::getline(list, h, '|');) headers.push_back(h);
  REQUIRE(headers.size() == 4);
  for (const std::string& header : headers) {
    std::ifstream in(header);
    REQUIRE(in);
    std::string line;
    std::size_t seen = 0;
    while (std::getline(in, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, define)) continue;
      ++seen;
      INFO(header << ": " << m[1].str());
      CHECK(find_header_macro(m[1].str()) != nullptr);
    }
    CHECK(seen > 0);
  }
}

TEST_CASE("suggestions prefer close, core, case-matching names", "[scenes][gl-names]") {
  CHECK(edit_distance("GL_LIGTH0", "GL_LIGHT0") == 1);  // a transposition is one edit
  CHECK(edit_distance("gl_light0", "GL_LIGHT0") == 0);  // case is free, a tie-breaker
  CHECK(edit_distance("abc", "") == 3);
  CHECK(closest_macro("GL_LIGTH0") == "GL_LIGHT0");
  CHECK(closest_macro("GL_DIFUSE") == "GL_DIFFUSE");
  CHECK(closest_macro("GL_TEXTURE_2") == "GL_TEXTURE_2D");
  CHECK(closest_macro("GL_QQQQQQQQQQQ") == "");
}
