// The promise "evaluated with C's semantics", checked against C itself: the same expressions are
// compiled by the C compiler (with <GL/gl.h> and <GL/glut.h>, so macros expand as in a real
// program), converted to each parameter or element type, printed exactly, and compared with what
// the parser produced.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fixedlight/scenes/parser.h"

using namespace fl::scenes;

namespace {

// Integer-typed expressions, and floating ones whose value is in [0, 255]: defined for every target.
const std::vector<std::string> kAnyTarget = {
    "1", "0x10", "010", "1u", "2L", "3UL", "4ll", "5ULL", "1/3", "-7/2", "-7%3", "5 % -3", "-5 / -3", "-16>>2",
    "~0", "1u-2u", "-1/2u", "0x80000000+0x80000000", "2147483647L+1", "-0xFFFFFFFF", "-2147483648",
    "4294967296L + 5", "GL_LIGHT0 + 1", "GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT", "GL_NEXT_BUFFER_NV * 3",
    "2 * GL_NEXT_BUFFER_NV", "GL_TRUE", "GL_FALSE", "GLUT_DOUBLE | GLUT_DEPTH", "1 << 30", "1u << 31",
    "0xF0 | 0x0F & 0x3C", "0x0F ^ 0xFF", "- - 2", "6 - 2 - 1", "(GLubyte)300", "(GLbyte)200", "(GLshort)40000",
    "(char)255", "(unsigned)-1", "(short unsigned int)65536", "(unsigned long)-1 >> 1", "0xFFFFFFFFFFFFFFFF",
    "18446744073709551615u / 3", "GL_ALL_ATTRIB_BITS", "-GL_ALL_ATTRIB_BITS", "GL_TIMEOUT_IGNORED",
    "GL_INVALID_INDEX", "(int) 2.9", "(GLuint) 3.99", ".5", "2.0f", "1.5e+1F", "0x1p-3", "0x1.8P1", "2.9",
    "255.5", "7 / 2 * 2.0", "1 + 2.5f", "2.5f * 2.5", "1.1L * 3", "100.0f / 3", "0.1f + 0.1f + 0.1f",
};

// Floating expressions of any value: converted to GLdouble and GLfloat.
const std::vector<std::string> kFloating = {
    "-3.0", "1e-05", "1.0/3.0", "1.0f/3.0f", "0.1f*3", "0.1*3", "0.1f+0.2", "16777217*1.0f", "16777217",
    "(GLdouble) 30", "(float) 1 / 3", "(int) -2.9", "GLU_TESS_MAX_COORD / 1e140", "1.1L", "(long double)1/3",
    "1e-310", "1e-40f", "123456789.0f", "3.4028234e38f", "1e38 * 3", "1.0 / 3 * 3", "(float)(1.0/3) * 3",
    "1e3f / 7", "0.7f - 0.1", "(GLfloat) 0.1 * (GLfloat) 0.1", "1e16 + 1", "1e16f + 1",
    "9007199254740993", "9007199254740993L * 1.0f", "GL_LIGHT0 * 0.5",
};

// Floating expressions outside float's range: GLdouble only (to GLfloat, C leaves them undefined).
const std::vector<std::string> kDoubleOnly = {
    "-1e300 / 7", "0x1.fffffffffffffp+1023", "1e308 + 1e307", "GLU_TESS_MAX_COORD", "-0x1p-1074",
};

struct Target {
  const char* c_conversion;  // printf arguments, with E for the expression
  const char* format;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Compiles and runs a C program printing `lines`; returns its output lines.
std::vector<std::string> run_c(const std::vector<std::string>& printfs) {
  const std::string dir = FL_SCENES_WORK_DIR;
  const std::string c_file = dir + "/c_semantics.c", exe = dir + "/c_semantics", out = dir + "/c_semantics.out",
                    log = dir + "/c_semantics.log";
  std::ofstream c(c_file);
  c << "#include <stdio.h>\n#include <GL/gl.h>\n#include <GL/glut.h>\nint main(void)\n{\n";
  for (const std::string& p : printfs) c << "  " << p << "\n";
  c << "  return 0;\n}\n";
  c.close();
  const std::string compile = std::string(FL_C_COMPILER) + " -std=c99 -O0 -ffp-contract=off -w " + c_file + " -o " +
                              exe + " > " + log + " 2>&1";
  if (std::system(compile.c_str()) != 0) FAIL("C compile failed:\n" << read_file(log));
  if (std::system((exe + " > " + out).c_str()) != 0) FAIL("C program failed");
  std::vector<std::string> lines;
  std::ifstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string printf_of(const std::string& format, const std::string& conversion, const std::string& expr) {
  std::string arg = conversion;
  arg.replace(arg.find('E'), 1, "(" + expr + ")");
  return "printf(\"" + format + "\\n\", " + arg + ");";
}

double parsed_real(const std::string& call) { return parse_scene(call, "c.scn").calls.at(0).args[0].real; }
int64_t parsed_int(const std::string& call) { return parse_scene(call, "c.scn").calls.at(0).args[0].integer; }
double parsed_element(const std::string& decl) { return parse_scene(decl, "c.scn").arrays.at(0).value(0); }

}  // namespace

TEST_CASE("expressions and conversions agree with the C compiler", "[scenes][c-semantics]") {
  struct Check {
    std::string expr;
    char target;  // D: GLdouble, F: GLfloat, I: GLint, B: GLubyte, U: GLuint element, S: GLshort element
  };
  std::vector<Check> checks;
  std::vector<std::string> printfs;
  const auto add = [&](const std::string& e, char target) {
    checks.push_back({e, target});
    switch (target) {
      case 'D': printfs.push_back(printf_of("%a", "(double)(GLdouble)E", e)); break;
      case 'F': printfs.push_back(printf_of("%a", "(double)(GLfloat)E", e)); break;
      case 'I': printfs.push_back(printf_of("%lld", "(long long)(GLint)E", e)); break;
      case 'B': printfs.push_back(printf_of("%lld", "(long long)(GLubyte)E", e)); break;
      case 'U': printfs.push_back(printf_of("%lld", "(long long)(GLuint)E", e)); break;
      case 'S': printfs.push_back(printf_of("%lld", "(long long)(GLshort)E", e)); break;
    }
  };
  for (const std::string& e : kAnyTarget)
    for (char t : {'D', 'F', 'I', 'B', 'U', 'S'}) add(e, t);
  for (const std::string& e : kFloating)
    for (char t : {'D', 'F'}) add(e, t);
  for (const std::string& e : kDoubleOnly) add(e, 'D');
  const std::vector<std::string> lines = run_c(printfs);
  REQUIRE(lines.size() == checks.size());

  for (std::size_t i = 0; i < checks.size(); ++i) {
    const Check& c = checks[i];
    INFO(c.target << ": " << c.expr << " (C printed " << lines[i] << ")");
    try {
      switch (c.target) {
        case 'D': CHECK(parsed_real("glClearDepth(" + c.expr + ");") == std::strtod(lines[i].c_str(), nullptr)); break;
        case 'F': CHECK(parsed_real("glPointSize(" + c.expr + ");") == std::strtod(lines[i].c_str(), nullptr)); break;
        case 'I': CHECK(parsed_int("glArrayElement(" + c.expr + ");") == std::stoll(lines[i])); break;
        case 'B': CHECK(parsed_int("glColor3ub(" + c.expr + ", 0, 0);") == std::stoll(lines[i])); break;
        case 'U':
          CHECK(parsed_element("GLuint a[] = { " + c.expr + " };") == static_cast<double>(std::stoll(lines[i])));
          break;
        case 'S':
          CHECK(parsed_element("GLshort a[] = { " + c.expr + " };") == static_cast<double>(std::stoll(lines[i])));
          break;
      }
    } catch (const ParseError& e) {
      FAIL_CHECK("the parser rejected it: " << e.what());
    }
  }
}
