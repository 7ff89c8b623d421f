// Programs and traces in (issue "Real programs in"): a C program recorded, an apitrace trace
// imported, and what each way in does with bad input.
#include <catch2/catch.hpp>

#include <fmt/format.h>
#include <snappy-c.h>
#include <sys/wait.h>

#include <GL/gl.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "fixedlight/conformance/inputs.h"
#include "fixedlight/conformance/replay.h"
#include "fixedlight/scenes/events.h"
#include "fixedlight/scenes/parser.h"
#include "fixedlight/scenes/record.h"
#include "fixedlight/scenes/trace_import.h"

namespace fc = fl::conformance;
namespace fs = std::filesystem;
using fl::scenes::ArrayDecl;
using fl::scenes::Call;
using fl::scenes::Fn;

namespace {

// ---------------------------------------------------------------- the stream GL sees

// What a replay hands the backends, written out call by call, with client arrays resolved to the
// values each draw reads: two scenes that give the same log give GL the same stream. Which
// gl*Pointer and glEnable/DisableClientState calls set the arrays up, and in which order, is not
// in the log (a recording writes GLUT shapes as glutSolidSphere, a trace as freeglut's array
// calls); what the draws read is. Texture-coordinate arrays are left out (not modelled).
class StreamLog : public fc::Backend {
 public:
  std::vector<std::string> lines;

  void call(const Call& c, const std::vector<ArrayDecl>& arrays) override {
    switch (c.fn) {
      case Fn::VertexPointer: bind(vertex_, c, arrays, 0, 1, 2, 3); return;
      case Fn::NormalPointer: bind(normal_, c, arrays, -1, 0, 1, 2); return;
      case Fn::ColorPointer: bind(color_, c, arrays, 0, 1, 2, 3); return;
      case Fn::TexCoordPointer: return;
      case Fn::EnableClientState:
      case Fn::DisableClientState:
        if (Binding* b = binding(c.args[0].integer)) b->enabled = c.fn == Fn::EnableClientState;
        return;
      case Fn::DrawArrays: {
        std::string line = fmt::format("glDrawArrays({}, {}, {})", c.args[0].integer, c.args[1].integer, c.args[2].integer);
        for (int64_t i = c.args[1].integer; i < c.args[1].integer + c.args[2].integer; ++i) line += element(i);
        lines.push_back(line);
        return;
      }
      case Fn::DrawElements: {
        const ArrayDecl& idx = arrays.at(c.args[3].array);
        std::string line = fmt::format("glDrawElements({}, {})", c.args[0].integer, c.args[1].integer);
        for (int64_t k = 0; k < c.args[1].integer; ++k)
          line += element(static_cast<int64_t>(idx.value(c.args[3].offset + static_cast<std::size_t>(k))));
        lines.push_back(line);
        return;
      }
      case Fn::ArrayElement: lines.push_back("glArrayElement" + element(c.args[0].integer)); return;
      default: break;
    }
    const auto& info = fl::scenes::fn_name(c.fn);
    std::string line = std::string(info) + "(";
    for (int i = 0; i < c.argc; ++i) {
      const fl::scenes::Arg& a = c.args[i];
      if (i) line += ", ";
      if (a.kind == fl::scenes::Arg::Kind::Array) {
        const ArrayDecl& d = arrays.at(a.array);
        line += "{";
        for (std::size_t k = a.offset; k < d.count && k < a.offset + 64; ++k) line += fmt::format("{} ", d.value(k));
        line += "}";
      } else if (a.kind == fl::scenes::Arg::Kind::Real) {
        line += fmt::format("{}", a.real);
      } else {
        line += std::to_string(a.integer);
      }
    }
    lines.push_back(line + ")");
  }
  fl::GLError take_error(bool) override { return fl::GLError::NoError; }
  void pass_through(uint32_t) override {}
  void texcoord_array(const float*, bool) override {}
  void end_frame(int k) override { lines.push_back("-- end of frame " + std::to_string(k)); }

 private:
  struct Binding {
    bool enabled = false;
    // The array by index into the replay's array list (which grows as GLUT shapes add theirs).
    const std::vector<ArrayDecl>* arrays = nullptr;
    uint32_t index = 0;
    const ArrayDecl* array() const { return arrays ? &arrays->at(index) : nullptr; }
    std::size_t offset = 0;
    int size = 3;
    std::size_t stride = 0;  // in elements of the array's type
  };
  Binding vertex_, normal_, color_;
  Binding* binding(int64_t client_state) {
    switch (client_state) {
      case GL_VERTEX_ARRAY: return &vertex_;
      case GL_NORMAL_ARRAY: return &normal_;
      case GL_COLOR_ARRAY: return &color_;
      default: return nullptr;
    }
  }
  void bind(Binding& b, const Call& c, const std::vector<ArrayDecl>& arrays, int size_arg, int, int stride_arg,
            int ptr_arg) {
    b.arrays = &arrays;
    b.index = c.args[ptr_arg].array;
    b.offset = c.args[ptr_arg].offset;
    b.size = size_arg < 0 ? 3 : static_cast<int>(c.args[size_arg].integer);
    const std::size_t es = fl::scenes::element_size(b.array()->type);
    b.stride = c.args[stride_arg].integer ? static_cast<std::size_t>(c.args[stride_arg].integer) / es
                                          : static_cast<std::size_t>(b.size);
  }
  std::string element(int64_t i) const {
    std::string out = " [";
    for (const Binding* b : {&vertex_, &normal_, &color_}) {
      const ArrayDecl* a = b->array();
      if (!b->enabled || !a) {
        out += "-;";
        continue;
      }
      for (int k = 0; k < b->size; ++k) {
        const std::size_t at = b->offset + static_cast<std::size_t>(i) * b->stride + static_cast<std::size_t>(k);
        out += at < a->count ? fmt::format("{} ", a->value(at)) : std::string("? ");
      }
      out += ";";
    }
    return out + "]";
  }
};

std::vector<std::string> stream_of(const fs::path& scene_file) {
  const fl::scenes::Scene scene = fl::scenes::load_scene(scene_file);
  StreamLog log;
  fc::ReplayOptions o;
  o.markers = false;
  o.errors = false;
  fc::replay(scene, log, o);
  return log.lines;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path work_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fixedlight-program-inputs-" + std::to_string(getpid())) / name;
  fs::create_directories(dir);
  return dir;
}

fs::path write_program(const std::string& name, const std::string& source) {
  const fs::path file = work_dir("programs") / (name + ".c");
  std::ofstream(file) << source;
  return file;
}

// A GLUT program around a display body.
std::string glut_program(const std::string& display_body, const std::string& extra = "",
                         const std::string& mode = "GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH") {
  return "#include <GL/glut.h>\n#include <stdlib.h>\n#include <stdio.h>\n" + extra +
         "\nstatic void display(void) {\n" + display_body +
         "\n}\nint main(int argc, char** argv) {\n  glutInit(&argc, argv);\n  glutInitDisplayMode(" + mode +
         ");\n  glutInitWindowSize(48, 40);\n  glutCreateWindow(\"t\");\n  glutDisplayFunc(display);\n"
         "  glutMainLoop();\n  return 0;\n}\n";
}

// ---------------------------------------------------------------- a trace writer for the tests

// apitrace's container and stream (apitrace.h), for traces the tests need but no program here
// could make: damaged ones, core-profile and GLES ones.
class TraceWriter {
 public:
  TraceWriter() {
    uint(6);  // version
    uint(6);  // semantic version
    string("process.name");
    string("test");
    string("");
  }
  // A call: function signature (defined at first use), then the arguments.
  struct Arg {
    enum Kind { UInt, SInt, Float, Double, Enum, Array, Blob, Null } kind = Null;
    int64_t i = 0;
    double d = 0;
    std::vector<Arg> items;
    std::string bytes;
  };
  void call(const std::string& name, const std::vector<std::string>& arg_names, const std::vector<Arg>& args,
            bool fake = false) {
    byte(0x00);
    uint(0);  // thread
    auto it = sigs_.find(name);
    if (it == sigs_.end()) {
      it = sigs_.emplace(name, sigs_.size() + 4).first;
      uint(it->second);
      string(name);
      uint(arg_names.size());
      for (const std::string& a : arg_names) string(a);
    } else {
      uint(it->second);
    }
    if (fake) {
      byte(0x05);
      uint(1);
    }
    for (std::size_t k = 0; k < args.size(); ++k) {
      byte(0x01);
      uint(k);
      value(args[k]);
    }
    byte(0x00);
    byte(0x01);
    uint(calls_++);
    byte(0x00);
  }
  // The whole file: 'a' 't' and one Snappy chunk (or `chunks` of them).
  std::string file(std::size_t chunk_size = 1 << 20) const {
    std::string out = "at";
    for (std::size_t at = 0; at < stream_.size(); at += chunk_size) {
      const std::string piece = stream_.substr(at, chunk_size);
      size_t len = snappy_max_compressed_length(piece.size());
      std::string compressed(len, '\0');
      snappy_compress(piece.data(), piece.size(), compressed.data(), &len);
      compressed.resize(len);
      for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((len >> (8 * b)) & 0xFF));
      out += compressed;
    }
    return out;
  }
  static Arg make(Arg::Kind kind, int64_t i = 0, double d = 0) {
    Arg a;
    a.kind = kind;
    a.i = i;
    a.d = d;
    return a;
  }
  static Arg u(int64_t v) { return make(Arg::UInt, v); }
  static Arg e(int64_t v) { return make(Arg::Enum, v); }
  static Arg f(double v) { return make(Arg::Float, 0, v); }
  static Arg list(std::vector<Arg> v) {
    Arg a = make(Arg::Array);
    a.items = std::move(v);
    return a;
  }

 private:
  void byte(int b) { stream_.push_back(static_cast<char>(b)); }
  void uint(uint64_t v) {
    do {
      const int b = v & 0x7f;
      v >>= 7;
      byte(v ? (b | 0x80) : b);
    } while (v);
  }
  void string(const std::string& s) {
    uint(s.size());
    stream_ += s;
  }
  void value(const Arg& a) {
    switch (a.kind) {
      case Arg::UInt: byte(0x04); uint(static_cast<uint64_t>(a.i)); break;
      case Arg::SInt: byte(0x03); uint(static_cast<uint64_t>(-a.i)); break;
      case Arg::Float: {
        byte(0x05);
        const float f = static_cast<float>(a.d);
        stream_.append(reinterpret_cast<const char*>(&f), 4);
        break;
      }
      case Arg::Double: byte(0x06); stream_.append(reinterpret_cast<const char*>(&a.d), 8); break;
      case Arg::Enum:
        byte(0x09);
        uint(1);  // one enum signature, defined at its first use with no names
        if (!enum_defined_) {
          uint(0);
          enum_defined_ = true;
        }
        byte(0x04);
        uint(static_cast<uint64_t>(a.i));
        break;
      case Arg::Array:
        byte(0x0b);
        uint(a.items.size());
        for (const Arg& x : a.items) value(x);
        break;
      case Arg::Blob: byte(0x08); uint(a.bytes.size()); stream_ += a.bytes; break;
      case Arg::Null: byte(0x00); break;
    }
  }
  std::string stream_;
  std::map<std::string, uint64_t> sigs_;
  uint64_t calls_ = 0;
  bool enum_defined_ = false;
};

// The start of a freeglut program's trace: a double-buffered, depth config, a context, the fake
// viewport that gives the drawable's size.
void glut_prologue(TraceWriter& t, int w, int h) {
  using T = TraceWriter;
  t.call("glXChooseFBConfig", {"dpy", "screen", "attribList", "nitems"},
         {T::u(1), T::u(0), T::list({T::e(5), T::e(1), T::e(12), T::u(1), T::e(0)}), T::list({T::u(1)})});
  t.call("glXMakeContextCurrent", {"dpy", "draw", "read", "ctx"}, {T::u(1), T::u(2), T::u(2), T::u(3)});
  t.call("glViewport", {"x", "y", "width", "height"}, {T::u(0), T::u(0), T::u(w), T::u(h)}, true);
}

fs::path write_trace(const std::string& name, const std::string& bytes) {
  const fs::path file = work_dir("traces") / (name + ".trace");
  std::ofstream(file, std::ios::binary) << bytes;
  return file;
}

}  // namespace

// ---------------------------------------------------------------- the two ways in agree

namespace {

// The corpus, and the folders FIXEDLIGHT_PROGRAM_DIRS names (colon-separated), to put other
// programs and their traces through the same test.
std::vector<fs::path> program_folders() {
  std::vector<fs::path> dirs{FL_CORPUS_DIR};
  if (const char* extra = std::getenv("FIXEDLIGHT_PROGRAM_DIRS")) {
    std::stringstream list(extra);
    for (std::string d; std::getline(list, d, ':');)
      if (!d.empty()) dirs.emplace_back(d);
  }
  return dirs;
}

}  // namespace

TEST_CASE("a trace of a corpus program gives GL the same stream as its recording", "[conformance][programs][traces]") {
  std::size_t pairs = 0;
  fc::PreparedInputs inputs;
  std::vector<fs::path> programs;
  for (const fs::path& dir : program_folders())
    for (const auto& e : fs::directory_iterator(dir)) programs.push_back(e.path());
  std::sort(programs.begin(), programs.end());
  for (const fs::path& program : programs) {
    const auto e = fs::directory_entry(program);
    if (e.path().extension() != ".c") continue;
    fs::path trace = e.path();
    trace.replace_extension(".trace");
    if (!fs::exists(trace)) continue;
    INFO(e.path().filename().string());
    const std::vector<std::string> recorded = stream_of(inputs.scene_for(e.path()));
    const std::vector<std::string> imported = stream_of(inputs.scene_for(trace));
    REQUIRE(recorded.size() > 10);
    std::size_t k = 0;
    while (k < recorded.size() && k < imported.size() && recorded[k] == imported[k]) ++k;
    INFO("the first difference, at line " << k << " of " << recorded.size() << " / " << imported.size() << ":\n"
                                          << "  recorded: " << (k < recorded.size() ? recorded[k].substr(0, 300) : "(end)")
                                          << "\n  imported: " << (k < imported.size() ? imported[k].substr(0, 300) : "(end)"));
    CHECK(recorded == imported);
    ++pairs;
  }
  CHECK(pairs >= 5);
}

TEST_CASE("a recorded or imported scene is valid C like every scene", "[conformance][programs][traces]") {
  // The scene language's promise: a scene is C inside a function body with <GL/gl.h> and
  // <GL/glut.h>. A recording's declarations (vertices_N, params_N, ...), its float literals and
  // the calls it keeps (window-system and unmodelled ones too) must compile as they are written,
  // with the conversions C would warn about made errors.
  fc::PreparedInputs inputs;
  const fs::path dir = work_dir("valid_c");
  std::size_t compiled = 0;
  for (const auto& e : fs::directory_iterator(FL_CORPUS_DIR)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".c" && ext != ".trace") continue;
    INFO(e.path().filename().string());
    const fs::path scene = inputs.scene_for(e.path());
    const fs::path wrapper = dir / (e.path().filename().string() + ".wrapper.c");
    std::ofstream(wrapper) << "#include <GL/gl.h>\n#include <GL/glut.h>\nvoid recorded_scene(void);\n"
                           << "void recorded_scene(void)\n{\n#include \"" << scene.string() << "\"\n}\n";
    const fs::path log = dir / (e.path().filename().string() + ".log");
    const std::string command = fmt::format(
        "cc -std=c99 -pedantic-errors -Werror=implicit-function-declaration -Werror=int-conversion "
        "-Werror=incompatible-pointer-types -Werror=discarded-qualifiers -Werror=overflow -c -o /dev/null '{}' > '{}' 2>&1",
        wrapper.string(), log.string());
    const int rc = std::system(command.c_str());
    INFO("the compiler said:\n" << read(log));
    CHECK(rc == 0);
    ++compiled;
  }
  CHECK(compiled >= 10);
}

// ---------------------------------------------------------------- recording a program

namespace {

std::string input_error(const fs::path& source, double time_limit = 60.0) {
  fc::InputOptions o;
  o.time_limit_seconds = time_limit;
  fc::PreparedInputs inputs(o);
  try {
    inputs.scene_for(source);
  } catch (const fc::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

fl::scenes::Scene recorded(const fs::path& source, const fc::InputOptions& o = {}) {
  fc::PreparedInputs inputs(o);
  return fl::scenes::load_scene(inputs.scene_for(source));
}

}  // namespace

TEST_CASE("a scene's GLU calls give GL the matrices libGLU gives to the bit", "[conformance][programs]") {
  // The same gluPerspective, gluLookAt and gluOrtho2D calls in a program (recorded: the GL calls
  // the system's libGLU makes) and in a scene (the parser's own arithmetic): the same stream.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> coord(-50.0, 50.0), unit(-1.0, 1.0), angle(1.0, 179.0),
      aspect(0.1, 8.0), near_plane(0.01, 5.0);
  std::string calls;
  const auto lit = [](double v) { return fmt::format("{}", v); };  // shortest round-trip literal
  for (int k = 0; k < 60; ++k) {
    calls += fmt::format("glLoadIdentity();\ngluPerspective({}, {}, {}, {});\n", lit(angle(rng)), lit(aspect(rng)),
                         lit(near_plane(rng)), lit(near_plane(rng) + 100.0 * std::abs(unit(rng))));
    calls += fmt::format("gluLookAt({}, {}, {}, {}, {}, {}, {}, {}, {});\n", lit(coord(rng)), lit(coord(rng)),
                         lit(coord(rng)), lit(coord(rng)), lit(coord(rng)), lit(coord(rng)), lit(unit(rng)),
                         lit(unit(rng)), lit(unit(rng)));
    calls += fmt::format("gluOrtho2D({}, {}, {}, {});\n", lit(coord(rng)), lit(coord(rng)), lit(coord(rng)),
                         lit(coord(rng)));
  }
  // Degenerate ones: GLU returns early, or normalises a zero vector (left as it is).
  calls += "gluPerspective(45.0, 1.0, 2.0, 2.0);\ngluPerspective(0.0, 1.0, 1.0, 10.0);\n"
           "gluPerspective(45.0, 0.0, 1.0, 10.0);\ngluLookAt(1, 2, 3, 1, 2, 3, 0, 1, 0);\n"
           "gluLookAt(0, 0, 5, 0, 0, 0, 0, 0, 1);\ngluLookAt(0, 0, 0, 0, 0, -1, 0, 1e-30, 0);\n";
  const fs::path p = write_program("glu_calls", glut_program("  glClear(GL_COLOR_BUFFER_BIT);\n" + calls +
                                                             "  glBegin(GL_POINTS); glVertex3f(0.5f, 0.5f, 0.5f); glEnd();\n"
                                                             "  glFlush();",
                                                             "#include <GL/glu.h>\n"));
  const fs::path scene = work_dir("programs") / "glu_calls.scn";
  std::ofstream(scene) << "glutInitWindowSize(48, 40);\nglutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH);\n"
                          "glDrawBuffer(GL_FRONT);\nglReadBuffer(GL_FRONT);\nglViewport(0, 0, 48, 40);\n"
                          "glClear(GL_COLOR_BUFFER_BIT);\n"
                       << calls << "glBegin(GL_POINTS); glVertex3f(0.5f, 0.5f, 0.5f); glEnd();\nglFlush();\n";
  fc::PreparedInputs inputs;
  const std::vector<std::string> from_program = stream_of(inputs.scene_for(p));
  const std::vector<std::string> from_scene = stream_of(scene);
  REQUIRE(from_program.size() > 300);
  std::size_t k = 0;
  while (k < from_program.size() && k < from_scene.size() && from_program[k] == from_scene[k]) ++k;
  INFO("the first difference, at line " << k << ":\n  program: "
                                        << (k < from_program.size() ? from_program[k] : "(end)")
                                        << "\n  scene:   " << (k < from_scene.size() ? from_scene[k] : "(end)"));
  CHECK(from_program == from_scene);
}

TEST_CASE("a recording holds the program's own values, bit for bit", "[conformance][programs]") {
  const fs::path p = write_program("exact_values", glut_program(R"(
  GLfloat m[4] = { 0.1f, 1e-40f, -0.0f, 3.4028235e38f };
  float angle = 0.0f, da = 0.7f;
  int i;
  glClear(GL_COLOR_BUFFER_BIT);
  glMaterialfv(GL_FRONT, GL_DIFFUSE, m);
  glBegin(GL_POINTS);
  for (i = 0; i < 3; ++i) glVertex3f(angle + 3 * da * i, (float) i / 3.0f, 1.0f / 7.0f);
  glEnd();
  glFlush();)"));
  const fl::scenes::Scene s = recorded(p);
  std::vector<float> material, vertices;
  for (const Call& c : s.calls) {
    if (c.fn == Fn::Materialfv) {
      const auto a = s.arrays[c.args[2].array].as<float>();
      material.assign(a.begin(), a.end());
    }
    if (c.fn == Fn::Vertex3f)
      for (int k = 0; k < 3; ++k) vertices.push_back(static_cast<float>(c.args[k].real));
  }
  const float want_m[4] = {0.1f, 1e-40f, -0.0f, 3.4028235e38f};
  REQUIRE(material.size() == 4);
  CHECK(std::memcmp(material.data(), want_m, sizeof want_m) == 0);
  // C computes angle + 3 * da * i in float: the recording has those floats, not double's.
  REQUIRE(vertices.size() == 9);
  volatile float da = 0.7f;
  for (int i = 0; i < 3; ++i) {
    const float x = 0.0f + 3 * da * static_cast<float>(i);
    CHECK(std::memcmp(&vertices[3 * i], &x, sizeof x) == 0);
    const float z = 1.0f / 7.0f;
    CHECK(std::memcmp(&vertices[3 * i + 2], &z, sizeof z) == 0);
  }
  CHECK(std::signbit(material[2]));
}

TEST_CASE("a recording runs reshape, display, events, idle and timers, then ends the program", "[conformance][programs]") {
  SECTION("an idle animation: --frames decides") {
    const fs::path p = write_program("idle", glut_program(R"(
  glClear(GL_COLOR_BUFFER_BIT);
  glRotatef(angle, 0, 0, 1);
  glutSolidCube(0.5);
  glutSwapBuffers();)", R"(
static float angle = 0.0f;
static void idle(void) { angle += 70.0f * glutGet(GLUT_ELAPSED_TIME) / 1000.0f; glutPostRedisplay(); }
#define glutMainLoop() (glutIdleFunc(idle), glutMainLoop()))", "GLUT_DOUBLE | GLUT_RGB"));
    fc::InputOptions o;
    o.frames = fc::parse_frame_range("5");
    const fl::scenes::Scene s = recorded(p, o);
    CHECK(s.frame_ends.size() == 5);
    std::vector<double> angles;
    for (const Call& c : s.calls)
      if (c.fn == Fn::Rotatef) angles.push_back(c.args[0].real);
    REQUIRE(angles.size() == 5);
    // The virtual clock advances 16 ms a frame: the same angles on every run.
    CHECK(angles[0] == 0.0);
    CHECK(angles[1] > 0.0);
    CHECK(std::is_sorted(angles.begin(), angles.end()));
    o.frames = fc::parse_frame_range("2-4");
    const fl::scenes::Scene later = recorded(p, o);
    CHECK(later.frame_ends.size() == 3);
  }
  SECTION("timers fire on the virtual clock; the program's own exit ends the recording whole") {
    const fs::path p = write_program("timer", glut_program(R"(
  glClear(GL_COLOR_BUFFER_BIT);
  glutWireCube(0.2 + 0.1 * ticks);
  glFlush();)", R"(
static int ticks = 0;
static void tick(int v) { if (++ticks == 3) exit(0); glutPostRedisplay(); glutTimerFunc(100, tick, v); }
#define glutMainLoop() (glutTimerFunc(100, tick, 0), glutMainLoop()))"));
    fc::InputOptions o;
    o.frames = fc::parse_frame_range("10");
    const fl::scenes::Scene s = recorded(p, o);
    CHECK(s.frame_ends.size() == 3);  // frames 0, 1, 2; the third tick exits before drawing
  }
  SECTION("keyboard, special-key and mouse events, each followed by a redisplay") {
    const fs::path p = write_program("events", glut_program(R"(
  glClear(GL_COLOR_BUFFER_BIT);
  glutWireCube(size);
  glFlush();)", R"(
static double size = 0.5;
static void key(unsigned char k, int x, int y) { (void)x; (void)y; if (k == 'a') size += 0.1; }
static void special(int k, int x, int y) { (void)x; (void)y; if (k == GLUT_KEY_UP) size += 0.2; }
static void mouse(int b, int s, int x, int y) { (void)x; (void)y; if (b == GLUT_LEFT_BUTTON && s == GLUT_DOWN) size = 0.1; }
#define glutMainLoop() (glutKeyboardFunc(key), glutSpecialFunc(special), glutMouseFunc(mouse), glutMainLoop()))"));
    const fs::path events = p.parent_path() / "events.events";
    std::ofstream(events) << "key a\nspecial UP\nclick left 10 10\n";
    fc::InputOptions o;
    o.events = events;
    const fl::scenes::Scene s = recorded(p, o);
    std::vector<double> sizes;
    for (const Call& c : s.calls)
      if (c.fn == Fn::glutWireCube) sizes.push_back(c.args[0].real);
    CHECK(s.frame_ends.size() == 4);
    REQUIRE(sizes.size() == 4);
    CHECK(sizes[0] == 0.5);
    CHECK(sizes[1] == 0.5 + 0.1);
    CHECK(sizes[2] == 0.5 + 0.1 + 0.2);
    CHECK(sizes[3] == 0.1);
  }
  SECTION("wait: the program runs on its own, timers and idle function, and the events decide the frames") {
    // A timer every 100 ms brightens the clear colour; an idle function turns the cube.
    const fs::path p = write_program("wait", glut_program(R"(
  glClearColor(0.1f * ticks, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glRotatef(angle, 0, 0, 1);
  glutWireCube(size);
  glutSwapBuffers();)", R"(
static int ticks = 0;
static float angle = 0.0f;
static double size = 0.5;
static void tick(int v) { ++ticks; glutTimerFunc(100, tick, v); }
static void idle(void) { angle += 1.0f; glutPostRedisplay(); }
static void key(unsigned char k, int x, int y) { (void)x; (void)y; if (k == 'i') glutIdleFunc(idle); if (k == 'b') size = 0.9; }
#define glutMainLoop() (glutTimerFunc(100, tick, 0), glutKeyboardFunc(key), glutMainLoop()))", "GLUT_DOUBLE | GLUT_RGB"));
    const fs::path events = p.parent_path() / "wait.events";
    // Without an idle function a wait draws nothing; the timers still fire (tick 3 by 350 ms).
    std::ofstream(events) << "wait 350\nkey i\nwait 48\nkey b\n";
    fc::InputOptions o;
    o.events = events;
    const fl::scenes::Scene s = recorded(p, o);
    std::vector<double> reds, angles, sizes;
    for (const Call& c : s.calls) {
      if (c.fn == Fn::ClearColor) reds.push_back(c.args[0].real);
      if (c.fn == Fn::Rotatef) angles.push_back(c.args[0].real);
      if (c.fn == Fn::glutWireCube) sizes.push_back(c.args[0].real);
    }
    // Frame 0 (the first display), frame 1 (key i's redisplay, ticks 3), then the idle function
    // draws for the 48 ms wait: 16 ms a frame, 3 frames; then key b's frame; then the end.
    CHECK(s.frame_ends.size() == 6);
    REQUIRE(reds.size() == 6);
    CHECK(reds[0] == 0.0);
    CHECK(reds[1] == static_cast<double>(0.1f * 3));
    REQUIRE(angles.size() == 6);
    CHECK(angles[1] == 0.0);
    CHECK(angles[2] == 1.0);
    CHECK(angles[4] == 3.0);
    REQUIRE(sizes.size() == 6);
    CHECK(sizes[4] == 0.5);
    CHECK(sizes[5] == 0.9);
  }
  SECTION("display lists are expanded where they are called; GLU arrives as the GL calls it makes") {
    const fs::path p = write_program("lists", glut_program(R"(
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!list) {
    list = glGenLists(1);
    glNewList(list, GL_COMPILE);
    glutSolidTorus(0.1, 0.3, 8, 12);
    glEndList();
  }
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  gluPerspective(40.0, 1.2, 1.0, 10.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  gluLookAt(0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
  glCallList(list);
  glTranslatef(0.5f, 0.0f, 0.0f);
  glCallList(list);
  glFlush();)", "#include <GL/glu.h>\nstatic GLuint list = 0;\n"));
    const fl::scenes::Scene s = recorded(p);
    std::size_t tori = 0, mult = 0;
    for (const Call& c : s.calls) {
      tori += c.fn == Fn::glutSolidTorus;
      mult += c.fn == Fn::MultMatrixd || c.fn == Fn::MultMatrixf;
    }
    CHECK(tori == 2);
    CHECK(mult == 2);  // gluPerspective's glMultMatrixd, gluLookAt's glMultMatrixf
  }
}

TEST_CASE("programs that cannot be recorded are named errors", "[conformance][programs][errors]") {
  SECTION("a program that does not compile shows the compiler's message") {
    const std::string e = input_error(write_program("broken", "int main(void) { return undeclared_thing; }\n"));
    CHECK(e.find("does not compile") != std::string::npos);
    CHECK(e.find("undeclared_thing") != std::string::npos);
  }
  SECTION("a program that crashes") {
    const std::string e =
        input_error(write_program("crash", glut_program("  glClear(GL_COLOR_BUFFER_BIT);\n  *(volatile int*)0 = 1;")));
    CHECK(e.find("crashed (signal 11") != std::string::npos);
    CHECK(e.find("nothing was written") != std::string::npos);
  }
  SECTION("a program that hangs") {
    const std::string e = input_error(write_program("hang", glut_program("  for (;;) glClear(GL_COLOR_BUFFER_BIT);")), 2.0);
    CHECK(e.find("past the time limit of 2 s") != std::string::npos);
  }
  SECTION("calls not in the supported set, named with counts") {
    const std::string e = input_error(write_program("unsupported", glut_program(R"(
  glClear(GL_COLOR_BUFFER_BIT);
  glRasterPos2i(0, 0);
  glRasterPos2i(1, 1);
  glPushAttrib(GL_ALL_ATTRIB_BITS);
  glPopAttrib();
  glFlush();)")));
    CHECK(e.find("glRasterPos2i is not supported by fixedlight (2 calls)") != std::string::npos);
    CHECK(e.find("glPushAttrib is not supported by fixedlight (1 call)") != std::string::npos);
    CHECK(e.find("glPopAttrib is not supported by fixedlight (1 call)") != std::string::npos);
  }
  SECTION("a program that never starts GLUT") {
    const std::string e = input_error(write_program("no_glut", "#include <stdio.h>\nint main(void) { puts(\"hi\"); return 0; }\n"));
    CHECK(e.find("without starting GLUT") != std::string::npos);
    CHECK(e.find("hi") != std::string::npos);  // what it printed
  }
  SECTION("a program that makes no window, or ends before its display function ran, drew nothing") {
    CHECK(input_error(write_program("no_window", "#include <GL/glut.h>\n#include <stdio.h>\nint main(int c, char** v) "
                                                 "{ glutInit(&c, v); puts(\"bye\"); return 0; }\n"))
              .find("the program ended without creating a GLUT window (glutCreateWindow): it drew nothing") !=
          std::string::npos);
    CHECK(input_error(write_program("no_loop", "#include <GL/glut.h>\nint main(int c, char** v) { glutInit(&c, v); "
                                               "glutCreateWindow(\"x\"); return 0; }\n"))
              .find("the program ended before it drew a frame (glutMainLoop never called its display function)") !=
          std::string::npos);
  }
  SECTION("a bad events file names the line and column") {
    const fs::path p = write_program("ok", glut_program("  glClear(GL_COLOR_BUFFER_BIT);\n  glFlush();"));
    const fs::path events = p.parent_path() / "bad.events";
    std::ofstream(events) << "key a\n  jump 3\n";
    fc::InputOptions o;
    o.events = events;
    fc::PreparedInputs inputs(o);
    try {
      inputs.scene_for(p);
      FAIL("no error");
    } catch (const fc::InputError& e) {
      CHECK(std::string(e.what()).find("bad.events:2:3: error: unknown event 'jump'") != std::string::npos);
    }
  }
}

TEST_CASE("fixedlight record writes its scene whole or not at all", "[conformance][programs][errors]") {
  const fs::path dir = work_dir("record_cli");
  const fs::path good = write_program("good", glut_program("  glClear(GL_COLOR_BUFFER_BIT);\n  glutSolidSphere(0.5, 8, 6);\n  glFlush();"));
  const fs::path bad = write_program("bad", glut_program("  glClear(GL_COLOR_BUFFER_BIT);\n  abort();"));
  for (const fs::path& p : {good, bad})
    REQUIRE(std::system(("cc -o " + p.string() + ".exe " + p.string() + " -lglut -lGLU -lGL -lm").c_str()) == 0);
  const fs::path out = dir / "out.scn";
  std::ofstream(out) << "glClear(GL_COLOR_BUFFER_BIT);\n";  // an earlier scene
  const auto run = [&](const fs::path& exe) {
    const std::string cmd = std::string(FL_FIXEDLIGHT_EXE) + " record -o " + out.string() + " -- " + exe.string() +
                            " > " + (dir / "log").string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  };
  CHECK(run(bad.string() + ".exe") == 2);
  CHECK(read(out) == "glClear(GL_COLOR_BUFFER_BIT);\n");  // untouched
  CHECK(read(dir / "log").find("crashed (signal 6") != std::string::npos);
  CHECK(run(good.string() + ".exe") == 0);
  const fl::scenes::Scene s = fl::scenes::load_scene(out);
  CHECK(s.window_width == 48);
  CHECK(s.window_height == 40);
  CHECK(read(out).find("Recorded by fixedlight record from") != std::string::npos);
}

// ---------------------------------------------------------------- importing a trace

namespace {

std::string import_error(const fs::path& trace) {
  const fl::scenes::TraceImportResult r = fl::scenes::import_trace(trace);
  return r.ok ? "(no error)" : r.message;
}

}  // namespace

TEST_CASE("a trace's floats are the ones it stores, not apitrace dump's 7 digits", "[conformance][traces]") {
  using T = TraceWriter;
  TraceWriter t;
  glut_prologue(t, 32, 24);
  t.call("glClear", {"mask"}, {T::u(GL_COLOR_BUFFER_BIT)});
  t.call("glBegin", {"mode"}, {T::e(GL_TRIANGLES)});
  const float xs[3] = {0.1f, 1.0f / 3.0f, 0.70000005f};
  for (float x : xs) t.call("glVertex3f", {"x", "y", "z"}, {T::f(x), T::f(-x), T::f(1e-40f)});
  t.call("glEnd", {}, {});
  t.call("glFlush", {}, {});
  t.call("glXSwapBuffers", {"dpy", "drawable"}, {T::u(1), T::u(2)});
  const fl::scenes::TraceImportResult r = fl::scenes::import_trace(write_trace("floats", t.file()));
  REQUIRE(r.ok);
  CHECK(r.frames == 1);
  const fl::scenes::Scene s = fl::scenes::parse_scene(r.scene_text, "floats.scn");
  CHECK(s.window_width == 32);
  CHECK(s.window_height == 24);
  CHECK(s.display_mode == (fl::scenes::kGlutDouble | fl::scenes::kGlutDepth));
  std::vector<float> x;
  for (const Call& c : s.calls)
    if (c.fn == Fn::Vertex3f) x.push_back(static_cast<float>(c.args[0].real));
  REQUIRE(x.size() == 3);
  CHECK(std::memcmp(x.data(), xs, sizeof xs) == 0);
  // glFlush then glXSwapBuffers is one glutSwapBuffers, one frame.
  CHECK(s.calls.back().fn == Fn::glutSwapBuffers);
  CHECK(s.frame_ends.size() == 1);
}

TEST_CASE("a trace's other GL contexts (freeglut's menu windows) are not the program's drawing", "[conformance][traces]") {
  // glutdino.c makes a menu: freeglut gives its window a context of its own (config without
  // depth) and calls glViewport in it. Only the program's window counts: its config, its calls,
  // its swaps.
  using T = TraceWriter;
  const auto menu_window = [](TraceWriter& t, bool draws) {
    t.call("glXChooseFBConfig", {"dpy", "screen", "attribList", "nitems"},
           {T::u(1), T::u(0), T::list({T::e(5), T::e(1), T::e(0)}), T::list({T::u(1)})});
    t.call("glXMakeContextCurrent", {"dpy", "draw", "read", "ctx"}, {T::u(1), T::u(7), T::u(7), T::u(8)});
    t.call("glViewport", {"x", "y", "width", "height"}, {T::u(0), T::u(0), T::u(90), T::u(40)}, true);
    t.call("glViewport", {"x", "y", "width", "height"}, {T::u(0), T::u(0), T::u(90), T::u(40)});
    if (draws) t.call("glClear", {"mask"}, {T::u(GL_COLOR_BUFFER_BIT)});
    t.call("glXSwapBuffers", {"dpy", "drawable"}, {T::u(1), T::u(7)});
    t.call("glXMakeContextCurrent", {"dpy", "draw", "read", "ctx"}, {T::u(1), T::u(2), T::u(2), T::u(3)});
  };
  TraceWriter t;
  glut_prologue(t, 32, 24);
  menu_window(t, false);
  t.call("glClear", {"mask"}, {T::u(GL_COLOR_BUFFER_BIT)});
  t.call("glXSwapBuffers", {"dpy", "drawable"}, {T::u(1), T::u(2)});
  const fl::scenes::TraceImportResult r = fl::scenes::import_trace(write_trace("menu", t.file()));
  REQUIRE(r.ok);
  const fl::scenes::Scene s = fl::scenes::parse_scene(r.scene_text, "menu.scn");
  CHECK(s.window_width == 32);
  CHECK(s.display_mode == (fl::scenes::kGlutDouble | fl::scenes::kGlutDepth));  // the first config's
  CHECK(s.frame_ends.size() == 1);                                               // the menu's swap is not a frame
  for (const Call& c : s.calls) CHECK(c.fn != Fn::Viewport);                     // nor its glViewport a call
  TraceWriter drawing;
  glut_prologue(drawing, 32, 24);
  menu_window(drawing, true);
  CHECK(import_error(write_trace("menu_draws", drawing.file()))
            .find("drawing in a second GL context (another window) is not supported by fixedlight (1 call)") !=
        std::string::npos);
}

TEST_CASE("traces that cannot be imported are named errors", "[conformance][traces][errors]") {
  using T = TraceWriter;
  const fs::path lecture = fs::path(FL_CORPUS_DIR) / "lecture_movelight.trace";
  const std::string bytes = read(lecture);
  REQUIRE(bytes.size() > 10000);
  SECTION("truncated") {
    CHECK(import_error(write_trace("half", bytes.substr(0, bytes.size() / 2))).find("truncated") != std::string::npos);
    CHECK(import_error(write_trace("cut", bytes.substr(0, bytes.size() - 3))).find("truncated") != std::string::npos);
  }
  SECTION("corrupt") {
    std::string flipped = bytes;
    for (std::size_t i = 100; i < 400; ++i) flipped[i] = static_cast<char>(flipped[i] ^ 0x5A);
    const std::string e = import_error(write_trace("flipped", flipped));
    CHECK(e != "(no error)");
    CHECK(import_error(write_trace("empty", "")).find("not an apitrace trace") != std::string::npos);
    CHECK(import_error(write_trace("text", "glClear(GL_COLOR_BUFFER_BIT);\n")).find("not an apitrace trace") !=
          std::string::npos);
    TraceWriter t;
    t.call("glClear", {"mask"}, {T::u(GL_COLOR_BUFFER_BIT)});
    std::string bad = t.file();
    bad[bad.size() - 1] = static_cast<char>(0xFF);  // inside the Snappy data
    CHECK(import_error(write_trace("bad_tail", bad)) != "(no error)");
  }
  SECTION("a core-profile program") {
    TraceWriter t;
    t.call("glXCreateContextAttribsARB", {"dpy", "config", "share_context", "direct", "attrib_list"},
           {T::u(1), T::u(2), T::u(0), T::u(1),
            T::list({T::e(0x2091), T::u(3), T::e(0x2092), T::u(3), T::e(0x9126), T::u(1), T::e(0)})});
    const std::string e = import_error(write_trace("core", t.file()));
    CHECK(e.find("core-profile OpenGL 3.3 program") != std::string::npos);
  }
  SECTION("an OpenGL ES program") {
    TraceWriter t;
    t.call("eglBindAPI", {"api"}, {T::e(0x30A0)});
    CHECK(import_error(write_trace("gles", t.file())).find("OpenGL ES program") != std::string::npos);
  }
  SECTION("calls not in the supported set, named with counts") {
    TraceWriter t;
    glut_prologue(t, 16, 16);
    t.call("glBitmap", {"width"}, {T::u(0)});
    t.call("glBitmap", {"width"}, {T::u(0)});
    t.call("glUseProgram", {"program"}, {T::u(3)});
    const std::string e = import_error(write_trace("unsupported", t.file()));
    CHECK(e.find("glBitmap is not supported by fixedlight (2 calls)") != std::string::npos);
    CHECK(e.find("glUseProgram is not supported by fixedlight (1 call)") != std::string::npos);
  }
  SECTION("--frames picks frames from a long trace") {
    fl::scenes::TraceImportOptions o;
    o.first_frame = 3;
    o.last_frame = 5;
    const fl::scenes::TraceImportResult r = fl::scenes::import_trace(lecture, o);
    REQUIRE(r.ok);
    CHECK(r.frames == 3);
    const fl::scenes::Scene s = fl::scenes::parse_scene(r.scene_text, "frames.scn");
    CHECK(s.frame_ends.size() == 3);
    o.first_frame = 40;
    o.last_frame = 41;
    CHECK(fl::scenes::import_trace(lecture, o).message.find("fewer than 41") != std::string::npos);
  }
}
