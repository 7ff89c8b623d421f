// Bit-exact comparison of fl::scenes' GLUT shape generator with the real freeglut library.
//
// This executable defines the GL entry points freeglut's libglut imports (every gl* symbol it
// links against) and glXGetProcAddressARB. The dynamic linker binds libglut's references to
// these definitions, so each glutSolid*/glutWire* call is captured exactly as freeglut issues
// it: client-state enables, array pointers (their contents are copied while the draw call
// runs), draw calls and index lists. The capture is then compared bit for bit with what
// glut_shapes.h says a backend must issue.
//
// GL 2.0 path: freeglut only draws through VBOs/vertex attributes when fgState.HasOpenGL20 is
// set (fgInitGL2 found glGenBuffers & co. through glutGetProcAddress at window creation) *and*
// the application called glutSetVertexAttribCoord3/Normal. The suite runs twice: once on a
// window created while glXGetProcAddressARB hides the seven GL 2.0 functions (HasOpenGL20 = 0,
// the 1.1 path is forced), and once on a window created while it hands out recording stubs for
// them (HasOpenGL20 = 1); both runs must be identical and must never reach a stub.
//
// Teapot normals are computed once per process (first call's size), so other first-call sizes
// run in child processes of this executable.
//
// Runs itself under `xvfb-run -a`; fails with a message if xvfb-run is not available.
#include <GL/gl.h>
#include <GL/glx.h>
#include <GL/freeglut.h>
#include <dlfcn.h>
#include <malloc.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "fixedlight/scenes/glut_shapes.h"

extern char** environ;

namespace {

// ------------------------------------------------------------------------------------------
// Capture of the GL call stream

enum class Ev { Enable, Disable, VertexPointer, NormalPointer, TexCoordPointer, DrawArrays, DrawElements, Other };

struct Event {
  Ev kind = Ev::Other;
  std::string name;  // for Other: the GL function
  GLenum cap_or_mode = 0;
  GLint size = 0;
  GLenum type = 0;
  GLsizei stride = 0;
  const void* ptr = nullptr;
  GLint first = 0;
  GLsizei count = 0;
  std::vector<uint32_t> indices;
};

struct Capture {
  std::vector<Event> events;
  std::vector<float> positions, normals, texcoords;  // array contents seen at draw time
  std::vector<std::string> problems;
  std::size_t full_vertex_count = 0;  // when > 0 and arrays are malloc'd: read this many
  bool arrays_malloced = false;
  std::size_t usable_bytes = 0;       // malloc_usable_size of the vertex array
};

Capture* g_cap = nullptr;
bool g_vertex_on = false, g_normal_on = false, g_tex_on = false;
const void* g_vptr = nullptr;
const void* g_nptr = nullptr;
const void* g_tptr = nullptr;

enum class Gl2Mode { Hide, Stub };
Gl2Mode g_gl2_mode = Gl2Mode::Hide;
std::vector<std::string> g_proc_requests;  // every glXGetProcAddressARB name
std::vector<std::string> g_gl2_calls;      // calls reaching the GL 2.0 stubs

template <class Fn>
Fn real(const char* name) {
  void* p = dlsym(RTLD_NEXT, name);
  if (!p) {
    std::fprintf(stderr, "freeglut_fidelity: cannot find the real %s\n", name);
    std::abort();
  }
  return reinterpret_cast<Fn>(p);
}

void note_other(const char* name) {
  if (g_cap) {
    Event e;
    e.kind = Ev::Other;
    e.name = name;
    g_cap->events.push_back(std::move(e));
  }
}

void snapshot(std::vector<float>& dst, const void* src, std::size_t comps, std::size_t nverts) {
  if (!src) return;
  if (dst.size() >= comps * nverts) return;
  const float* f = static_cast<const float*>(src);
  dst.assign(f, f + comps * nverts);
}

// Called inside a draw with the largest vertex index it references.
void capture_arrays(std::size_t max_index) {
  std::size_t n = max_index + 1;
  if (g_cap->arrays_malloced && g_vptr) {
    g_cap->usable_bytes = malloc_usable_size(const_cast<void*>(g_vptr));
    if (g_cap->full_vertex_count > 0 && g_cap->usable_bytes >= g_cap->full_vertex_count * 12)
      n = std::max(n, g_cap->full_vertex_count);
  }
  if (g_vertex_on) snapshot(g_cap->positions, g_vptr, 3, n);
  if (g_normal_on) snapshot(g_cap->normals, g_nptr, 3, n);
  if (g_tex_on) snapshot(g_cap->texcoords, g_tptr, 2, n);
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Interposed GL entry points: the ones freeglut's array path uses ...

extern "C" {

void GLAPIENTRY glEnableClientState(GLenum cap) {
  if (!g_cap) return real<void (*)(GLenum)>("glEnableClientState")(cap);
  if (cap == GL_VERTEX_ARRAY) g_vertex_on = true;
  if (cap == GL_NORMAL_ARRAY) g_normal_on = true;
  if (cap == GL_TEXTURE_COORD_ARRAY) g_tex_on = true;
  Event e;
  e.kind = Ev::Enable;
  e.cap_or_mode = cap;
  g_cap->events.push_back(std::move(e));
}

void GLAPIENTRY glDisableClientState(GLenum cap) {
  if (!g_cap) return real<void (*)(GLenum)>("glDisableClientState")(cap);
  if (cap == GL_VERTEX_ARRAY) g_vertex_on = false;
  if (cap == GL_NORMAL_ARRAY) g_normal_on = false;
  if (cap == GL_TEXTURE_COORD_ARRAY) g_tex_on = false;
  Event e;
  e.kind = Ev::Disable;
  e.cap_or_mode = cap;
  g_cap->events.push_back(std::move(e));
}

void GLAPIENTRY glVertexPointer(GLint size, GLenum type, GLsizei stride, const GLvoid* ptr) {
  if (!g_cap) return real<void (*)(GLint, GLenum, GLsizei, const GLvoid*)>("glVertexPointer")(size, type, stride, ptr);
  g_vptr = ptr;
  Event e;
  e.kind = Ev::VertexPointer;
  e.size = size;
  e.type = type;
  e.stride = stride;
  e.ptr = ptr;
  g_cap->events.push_back(std::move(e));
}

void GLAPIENTRY glNormalPointer(GLenum type, GLsizei stride, const GLvoid* ptr) {
  if (!g_cap) return real<void (*)(GLenum, GLsizei, const GLvoid*)>("glNormalPointer")(type, stride, ptr);
  g_nptr = ptr;
  Event e;
  e.kind = Ev::NormalPointer;
  e.size = 3;
  e.type = type;
  e.stride = stride;
  e.ptr = ptr;
  g_cap->events.push_back(std::move(e));
}

void GLAPIENTRY glTexCoordPointer(GLint size, GLenum type, GLsizei stride, const GLvoid* ptr) {
  if (!g_cap) return real<void (*)(GLint, GLenum, GLsizei, const GLvoid*)>("glTexCoordPointer")(size, type, stride, ptr);
  g_tptr = ptr;
  Event e;
  e.kind = Ev::TexCoordPointer;
  e.size = size;
  e.type = type;
  e.stride = stride;
  e.ptr = ptr;
  g_cap->events.push_back(std::move(e));
}

void GLAPIENTRY glDrawArrays(GLenum mode, GLint first, GLsizei count) {
  if (!g_cap) return real<void (*)(GLenum, GLint, GLsizei)>("glDrawArrays")(mode, first, count);
  Event e;
  e.kind = Ev::DrawArrays;
  e.cap_or_mode = mode;
  e.first = first;
  e.count = count;
  g_cap->events.push_back(std::move(e));
  if (count > 0) capture_arrays(static_cast<std::size_t>(first) + static_cast<std::size_t>(count) - 1);
}

void GLAPIENTRY glDrawElements(GLenum mode, GLsizei count, GLenum type, const GLvoid* indices) {
  if (!g_cap) return real<void (*)(GLenum, GLsizei, GLenum, const GLvoid*)>("glDrawElements")(mode, count, type, indices);
  Event e;
  e.kind = Ev::DrawElements;
  e.cap_or_mode = mode;
  e.count = count;
  e.type = type;
  std::size_t max_index = 0;
  for (GLsizei i = 0; i < count; ++i) {
    uint32_t v = 0;
    if (type == GL_UNSIGNED_SHORT) v = static_cast<const GLushort*>(indices)[i];
    else if (type == GL_UNSIGNED_BYTE) v = static_cast<const GLubyte*>(indices)[i];
    else if (type == GL_UNSIGNED_INT) v = static_cast<const GLuint*>(indices)[i];
    e.indices.push_back(v);
    max_index = std::max<std::size_t>(max_index, v);
  }
  g_cap->events.push_back(std::move(e));
  if (count > 0) capture_arrays(max_index);
}

// ... and every other gl* function libglut imports (nm -D libglut.so.3): forwarded to the real
// GL, and flagged if one of them is reached while a shape is being drawn.
#define FL_FORWARD(ret, name, params, args)            \
  ret GLAPIENTRY name params {                         \
    note_other(#name);                                 \
    static auto fn = real<ret(*) params>(#name);       \
    return fn args;                                    \
  }
FL_FORWARD(void, glBegin, (GLenum a), (a))
FL_FORWARD(void, glBitmap, (GLsizei a, GLsizei b, GLfloat c, GLfloat d, GLfloat e, GLfloat f, const GLubyte* g), (a, b, c, d, e, f, g))
FL_FORWARD(void, glColor4f, (GLfloat a, GLfloat b, GLfloat c, GLfloat d), (a, b, c, d))
FL_FORWARD(void, glColor4fv, (const GLfloat* a), (a))
FL_FORWARD(void, glDisable, (GLenum a), (a))
FL_FORWARD(void, glDrawBuffer, (GLenum a), (a))
FL_FORWARD(void, glEnd, (void), ())
FL_FORWARD(void, glFlush, (void), ())
FL_FORWARD(GLenum, glGetError, (void), ())
FL_FORWARD(void, glGetFloatv, (GLenum a, GLfloat* b), (a, b))
FL_FORWARD(void, glGetIntegerv, (GLenum a, GLint* b), (a, b))
FL_FORWARD(const GLubyte*, glGetString, (GLenum a), (a))
FL_FORWARD(void, glLoadIdentity, (void), ())
FL_FORWARD(void, glMatrixMode, (GLenum a), (a))
FL_FORWARD(void, glOrtho, (GLdouble a, GLdouble b, GLdouble c, GLdouble d, GLdouble e, GLdouble f), (a, b, c, d, e, f))
FL_FORWARD(void, glPixelStorei, (GLenum a, GLint b), (a, b))
FL_FORWARD(void, glPopAttrib, (void), ())
FL_FORWARD(void, glPopClientAttrib, (void), ())
FL_FORWARD(void, glPopMatrix, (void), ())
FL_FORWARD(void, glPushAttrib, (GLbitfield a), (a))
FL_FORWARD(void, glPushClientAttrib, (GLbitfield a), (a))
FL_FORWARD(void, glPushMatrix, (void), ())
FL_FORWARD(void, glRasterPos2i, (GLint a, GLint b), (a, b))
FL_FORWARD(void, glReadBuffer, (GLenum a), (a))
FL_FORWARD(void, glTranslatef, (GLfloat a, GLfloat b, GLfloat c), (a, b, c))
FL_FORWARD(void, glVertex2f, (GLfloat a, GLfloat b), (a, b))
FL_FORWARD(void, glVertex2i, (GLint a, GLint b), (a, b))
FL_FORWARD(void, glViewport, (GLint a, GLint b, GLsizei c, GLsizei d), (a, b, c, d))
#undef FL_FORWARD

}  // extern "C"

namespace {

// Stand-ins for the GL 2.0 functions fgInitGL2 looks up; reaching one is a test failure.
void APIENTRY stub_gen_buffers(GLsizei n, GLuint* ids) {
  g_gl2_calls.push_back("glGenBuffers");
  for (GLsizei i = 0; i < n; ++i) ids[i] = 1;
}
void APIENTRY stub_delete_buffers(GLsizei, const GLuint*) { g_gl2_calls.push_back("glDeleteBuffers"); }
void APIENTRY stub_bind_buffer(GLenum, GLuint) { g_gl2_calls.push_back("glBindBuffer"); }
void APIENTRY stub_buffer_data(GLenum, GLsizeiptr, const void*, GLenum) { g_gl2_calls.push_back("glBufferData"); }
void APIENTRY stub_vertex_attrib_pointer(GLuint, GLint, GLenum, GLboolean, GLsizei, const void*) {
  g_gl2_calls.push_back("glVertexAttribPointer");
}
void APIENTRY stub_enable_attrib(GLuint) { g_gl2_calls.push_back("glEnableVertexAttribArray"); }
void APIENTRY stub_disable_attrib(GLuint) { g_gl2_calls.push_back("glDisableVertexAttribArray"); }

struct Gl2Stub {
  const char* name;
  __GLXextFuncPtr fn;
};
const Gl2Stub kGl2Stubs[] = {
    {"glGenBuffers", reinterpret_cast<__GLXextFuncPtr>(&stub_gen_buffers)},
    {"glDeleteBuffers", reinterpret_cast<__GLXextFuncPtr>(&stub_delete_buffers)},
    {"glBindBuffer", reinterpret_cast<__GLXextFuncPtr>(&stub_bind_buffer)},
    {"glBufferData", reinterpret_cast<__GLXextFuncPtr>(&stub_buffer_data)},
    {"glVertexAttribPointer", reinterpret_cast<__GLXextFuncPtr>(&stub_vertex_attrib_pointer)},
    {"glEnableVertexAttribArray", reinterpret_cast<__GLXextFuncPtr>(&stub_enable_attrib)},
    {"glDisableVertexAttribArray", reinterpret_cast<__GLXextFuncPtr>(&stub_disable_attrib)},
};

}  // namespace

extern "C" __GLXextFuncPtr glXGetProcAddressARB(const GLubyte* name) {
  const char* n = reinterpret_cast<const char*>(name);
  g_proc_requests.emplace_back(n);
  if (g_cap) g_cap->problems.push_back(std::string("glXGetProcAddressARB(\"") + n + "\") called while drawing");
  for (const Gl2Stub& s : kGl2Stubs)
    if (std::strcmp(s.name, n) == 0) return g_gl2_mode == Gl2Mode::Hide ? nullptr : s.fn;
  static auto fn = real<__GLXextFuncPtr (*)(const GLubyte*)>("glXGetProcAddressARB");
  return fn(name);
}

namespace {

// ------------------------------------------------------------------------------------------
// Comparison

using fl::scenes::ShapeMesh;

const char* gl_name(GLenum e) {
  switch (e) {
    case GL_VERTEX_ARRAY: return "GL_VERTEX_ARRAY";
    case GL_NORMAL_ARRAY: return "GL_NORMAL_ARRAY";
    case GL_TEXTURE_COORD_ARRAY: return "GL_TEXTURE_COORD_ARRAY";
    case GL_LINES: return "GL_LINES";
    case GL_LINE_LOOP: return "GL_LINE_LOOP";
    case GL_LINE_STRIP: return "GL_LINE_STRIP";
    case GL_TRIANGLES: return "GL_TRIANGLES";
    case GL_TRIANGLE_STRIP: return "GL_TRIANGLE_STRIP";
    case GL_FLOAT: return "GL_FLOAT";
    case GL_UNSIGNED_SHORT: return "GL_UNSIGNED_SHORT";
    default: return "?";
  }
}

std::string describe(const Event& e) {
  char buf[256];
  switch (e.kind) {
    case Ev::Enable: std::snprintf(buf, sizeof buf, "glEnableClientState(%s)", gl_name(e.cap_or_mode)); break;
    case Ev::Disable: std::snprintf(buf, sizeof buf, "glDisableClientState(%s)", gl_name(e.cap_or_mode)); break;
    case Ev::VertexPointer:
      std::snprintf(buf, sizeof buf, "glVertexPointer(%d, %s, %d, ptr)", e.size, gl_name(e.type), e.stride);
      break;
    case Ev::NormalPointer: std::snprintf(buf, sizeof buf, "glNormalPointer(%s, %d, ptr)", gl_name(e.type), e.stride); break;
    case Ev::TexCoordPointer:
      std::snprintf(buf, sizeof buf, "glTexCoordPointer(%d, %s, %d, ptr)", e.size, gl_name(e.type), e.stride);
      break;
    case Ev::DrawArrays:
      std::snprintf(buf, sizeof buf, "glDrawArrays(%s, %d, %d)", gl_name(e.cap_or_mode), e.first, e.count);
      break;
    case Ev::DrawElements:
      std::snprintf(buf, sizeof buf, "glDrawElements(%s, %d, %s, [%zu indices])", gl_name(e.cap_or_mode), e.count,
                    gl_name(e.type), e.indices.size());
      break;
    case Ev::Other: std::snprintf(buf, sizeof buf, "%s(...)", e.name.c_str()); break;
  }
  return buf;
}

// The call sequence glut_shapes.h documents for replaying `m`.
std::vector<Event> expected_events(const ShapeMesh& m) {
  std::vector<Event> out;
  if (m.draws.empty()) return out;
  auto add = [&](Ev k, GLenum cap) {
    Event e;
    e.kind = k;
    e.cap_or_mode = cap;
    out.push_back(std::move(e));
  };
  auto add_ptr = [&](Ev k, GLint size) {
    Event e;
    e.kind = k;
    e.size = size;
    e.type = GL_FLOAT;
    e.stride = 0;
    out.push_back(std::move(e));
  };
  const bool tex = !m.texcoords.empty();
  add(Ev::Enable, GL_VERTEX_ARRAY);
  add(Ev::Enable, GL_NORMAL_ARRAY);
  add_ptr(Ev::VertexPointer, 3);
  add_ptr(Ev::NormalPointer, 3);
  if (tex) {
    add(Ev::Enable, GL_TEXTURE_COORD_ARRAY);
    add_ptr(Ev::TexCoordPointer, 2);
  }
  for (const auto& d : m.draws) {
    Event e;
    e.cap_or_mode = d.mode;
    if (d.indices.empty()) {
      e.kind = Ev::DrawArrays;
      e.first = static_cast<GLint>(d.first);
      e.count = static_cast<GLsizei>(d.count);
    } else {
      e.kind = Ev::DrawElements;
      e.count = static_cast<GLsizei>(d.indices.size());
      e.type = d.index_type;
      e.indices = d.indices;
    }
    out.push_back(std::move(e));
  }
  add(Ev::Disable, GL_VERTEX_ARRAY);
  add(Ev::Disable, GL_NORMAL_ARRAY);
  if (tex) add(Ev::Disable, GL_TEXTURE_COORD_ARRAY);
  return out;
}

bool same_event(const Event& a, const Event& b, std::string& why) {
  if (a.kind != b.kind) return why = "different call", false;
  switch (a.kind) {
    case Ev::Enable:
    case Ev::Disable: return a.cap_or_mode == b.cap_or_mode || (why = "different array", false);
    case Ev::VertexPointer:
    case Ev::NormalPointer:
    case Ev::TexCoordPointer:
      if (a.size != b.size || a.type != b.type || a.stride != b.stride) return why = "different size/type/stride", false;
      return true;
    case Ev::DrawArrays:
      return (a.cap_or_mode == b.cap_or_mode && a.first == b.first && a.count == b.count) ||
             (why = "different mode/first/count", false);
    case Ev::DrawElements:
      if (a.cap_or_mode != b.cap_or_mode || a.count != b.count || a.type != b.type)
        return why = "different mode/count/type", false;
      for (std::size_t i = 0; i < a.indices.size(); ++i)
        if (a.indices[i] != b.indices[i]) {
          why = "index " + std::to_string(i) + ": freeglut " + std::to_string(a.indices[i]) + ", generator " +
                std::to_string(b.indices[i]);
          return false;
        }
      return true;
    case Ev::Other: return a.name == b.name || (why = "different call", false);
  }
  return true;
}

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// First bitwise difference between freeglut's array and the generator's, or "".
std::string compare_floats(const char* what, const std::vector<float>& got, const std::vector<float>& want) {
  char buf[320];
  if (got.size() != want.size()) {
    std::snprintf(buf, sizeof buf, "%s: freeglut passed %zu floats, generator has %zu", what, got.size(), want.size());
    return buf;
  }
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (bits(got[i]) != bits(want[i])) {
      std::size_t nd = 0;
      for (std::size_t j = i; j < got.size(); ++j) nd += bits(got[j]) != bits(want[j]);
      std::snprintf(buf, sizeof buf, "%s[%zu]: freeglut 0x%08" PRIx32 " (%.9g), generator 0x%08" PRIx32 " (%.9g); %zu floats differ",
                    what, i, bits(got[i]), static_cast<double>(got[i]), bits(want[i]), static_cast<double>(want[i]), nd);
      return buf;
    }
  }
  return "";
}

struct Stats {
  int passed = 0, failed = 0;
};

// Draws one shape through freeglut, captures it, compares it with `want`.
void check(Stats& st, const std::string& label, const std::function<void()>& draw, const ShapeMesh& want,
           bool arrays_malloced) {
  Capture cap;
  cap.arrays_malloced = arrays_malloced;
  cap.full_vertex_count = want.vertex_count();
  g_vertex_on = g_normal_on = g_tex_on = false;
  g_vptr = g_nptr = g_tptr = nullptr;
  const std::size_t gl2_before = g_gl2_calls.size();
  g_cap = &cap;
  draw();
  g_cap = nullptr;

  std::vector<std::string> errs = cap.problems;
  if (g_gl2_calls.size() != gl2_before) errs.push_back("freeglut took the GL 2.0 path (" + g_gl2_calls.back() + ")");

  const std::vector<Event> exp = expected_events(want);
  const std::size_t n = std::min(exp.size(), cap.events.size());
  for (std::size_t i = 0; i < n; ++i) {
    std::string why;
    if (!same_event(cap.events[i], exp[i], why)) {
      errs.push_back("call " + std::to_string(i) + ": freeglut " + describe(cap.events[i]) + ", generator " +
                     describe(exp[i]) + " (" + why + ")");
      break;
    }
  }
  if (exp.size() != cap.events.size()) {
    std::string msg = "freeglut made " + std::to_string(cap.events.size()) + " GL calls, generator expects " +
                      std::to_string(exp.size());
    if (cap.events.size() > n) msg += "; first extra freeglut call: " + describe(cap.events[n]);
    if (exp.size() > n) msg += "; first missing call: " + describe(exp[n]);
    errs.push_back(msg);
  }
  if (!want.draws.empty()) {
    for (const auto& [what, got, w] : {std::tuple{"positions", &cap.positions, &want.positions},
                                       std::tuple{"normals", &cap.normals, &want.normals},
                                       std::tuple{"texcoords", &cap.texcoords, &want.texcoords}}) {
      std::string d = compare_floats(what, *got, *w);
      if (!d.empty()) errs.push_back(d);
    }
    if (arrays_malloced) {
      // freeglut mallocs exactly vertex_count * 3 floats; glibc rounds a heap chunk up by at most
      // 24 bytes and an mmap'd (large) one up to whole pages.
      const std::size_t need = want.vertex_count() * 12;
      if (cap.usable_bytes < need || cap.usable_bytes >= need + 4096 + 32)
        errs.push_back("freeglut's vertex buffer holds " + std::to_string(cap.usable_bytes) + " bytes, generator needs " +
                       std::to_string(need));
    }
  }

  std::size_t nidx = 0;
  for (const auto& d : want.draws) nidx += d.indices.size();
  if (errs.empty()) {
    ++st.passed;
    std::printf("  ok    %-48s %6zu vertices %5zu draws %6zu indices\n", label.c_str(), want.vertex_count(),
                want.draws.size(), nidx);
  } else {
    ++st.failed;
    std::printf("  FAIL  %s\n", label.c_str());
    for (const auto& e : errs) std::printf("          %s\n", e.c_str());
  }
}

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}
std::string num(double v) { return fmt("%.9g", v); }

// Teapot history: the size of the first solid / wire teapot call made in this process.
double g_first_solid_teapot = NAN, g_first_wire_teapot = NAN;

void teapot_checks(Stats& st, const std::vector<double>& sizes) {
  for (double s : sizes) {
    if (std::isnan(g_first_solid_teapot)) g_first_solid_teapot = s;
    check(st, "glutSolidTeapot(" + num(s) + ") [normals of " + num(g_first_solid_teapot) + "]",
          [s] { glutSolidTeapot(s); }, fl::scenes::glut_solid_teapot(s, g_first_solid_teapot), false);
  }
  for (double s : sizes) {
    if (std::isnan(g_first_wire_teapot)) g_first_wire_teapot = s;
    check(st, "glutWireTeapot(" + num(s) + ") [normals of " + num(g_first_wire_teapot) + "]",
          [s] { glutWireTeapot(s); }, fl::scenes::glut_wire_teapot(s, g_first_wire_teapot), false);
  }
}

void suite(Stats& st) {
  using namespace fl::scenes;
  struct Round {
    double r;
    int a, b;
  };
  // Sphere: radius, slices, stacks. Includes the degenerate (nothing drawn) and GLushort-wrap cases.
  const Round spheres[] = {{1, 16, 16},   {0.5, 3, 2},      {2, 1, 2},       {1, 2, 2},      {1, 3, 3},
                           {0.1, 32, 17}, {-1.5, 7, 5},     {0, 8, 8},       {1e-3, 5, 4},   {1e6, 11, 13},
                           {3.7, 24, 12}, {1, 0, 5},        {1, 5, 1},       {1, 5, 0},      {1, 5, -3},
                           {1, 1000, 3},  {1, 3, 1000},     {1, 256, 256},   {1, 300, 300},  {0.75, 65535, 2}};
  for (const auto& p : spheres) {
    const std::string args = num(p.r) + ", " + std::to_string(p.a) + ", " + std::to_string(p.b) + ")";
    check(st, "glutSolidSphere(" + args, [&] { glutSolidSphere(p.r, p.a, p.b); }, glut_solid_sphere(p.r, p.a, p.b), true);
    check(st, "glutWireSphere(" + args, [&] { glutWireSphere(p.r, p.a, p.b); }, glut_wire_sphere(p.r, p.a, p.b), true);
  }

  // Cone: base, height, slices, stacks.
  struct ConeP {
    double base, height;
    int slices, stacks;
  };
  const ConeP cones[] = {{1, 2, 16, 8},  {0.5, 1, 3, 1},  {1, 1, 1, 1},    {1, 1, 2, 1},   {1, -2, 5, 3},
                         {-1, 2, 5, 3},  {0, 1, 6, 2},    {1, 0, 6, 2},    {0, 0, 4, 2},   {0.3, 0.7, 13, 7},
                         {1e-3, 1e3, 9, 4}, {1, 2, 0, 3}, {1, 2, 4, 0},    {1, 2, 4, -1},  {2, 3, 1000, 1},
                         {2, 3, 3, 1000}, {2, 3, 256, 254}, {1, 2, 300, 300}};
  for (const auto& p : cones) {
    const std::string args = num(p.base) + ", " + num(p.height) + ", " + std::to_string(p.slices) + ", " +
                             std::to_string(p.stacks) + ")";
    check(st, "glutSolidCone(" + args, [&] { glutSolidCone(p.base, p.height, p.slices, p.stacks); },
          glut_solid_cone(p.base, p.height, p.slices, p.stacks), true);
    check(st, "glutWireCone(" + args, [&] { glutWireCone(p.base, p.height, p.slices, p.stacks); },
          glut_wire_cone(p.base, p.height, p.slices, p.stacks), true);
  }

  // Torus: inner radius, outer radius, sides, rings.
  struct TorusP {
    double inner, outer;
    int sides, rings;
  };
  const TorusP tori[] = {{0.25, 1, 8, 16}, {0.5, 1, 2, 2},   {1, 0.5, 3, 3},    {0, 1, 4, 4},     {-0.3, 1, 5, 7},
                         {0.2, -1, 6, 6},  {0.1, 0.3, 30, 45}, {0.25, 1, 1, 10}, {0.25, 1, 10, 1}, {0.3, 1, 0, 0},
                         {0.3, 1, -4, 6},  {0.2, 1, 3, 1000}, {0.2, 1, 1000, 3}, {0.1, 1, 256, 256}, {0.1, 1, 300, 300}};
  for (const auto& p : tori) {
    const std::string args = num(p.inner) + ", " + num(p.outer) + ", " + std::to_string(p.sides) + ", " +
                             std::to_string(p.rings) + ")";
    check(st, "glutSolidTorus(" + args, [&] { glutSolidTorus(p.inner, p.outer, p.sides, p.rings); },
          glut_solid_torus(p.inner, p.outer, p.sides, p.rings), true);
    check(st, "glutWireTorus(" + args, [&] { glutWireTorus(p.inner, p.outer, p.sides, p.rings); },
          glut_wire_torus(p.inner, p.outer, p.sides, p.rings), true);
  }

  // Cube: size 1 draws freeglut's static arrays, anything else a scaled malloc'd copy.
  for (double s : {1.0, 0.5, 2.0, 2.5, -1.0, 0.0, -0.0, 1e-3, 0.3, 1e30, 1.0000001}) {
    check(st, "glutSolidCube(" + num(s) + ")", [&] { glutSolidCube(s); }, glut_solid_cube(s), false);
    check(st, "glutWireCube(" + num(s) + ")", [&] { glutWireCube(s); }, glut_wire_cube(s), false);
  }

  // The polyhedra of fixed size.
  check(st, "glutSolidTetrahedron()", [] { glutSolidTetrahedron(); }, glut_solid_tetrahedron(), false);
  check(st, "glutWireTetrahedron()", [] { glutWireTetrahedron(); }, glut_wire_tetrahedron(), false);
  check(st, "glutSolidOctahedron()", [] { glutSolidOctahedron(); }, glut_solid_octahedron(), false);
  check(st, "glutWireOctahedron()", [] { glutWireOctahedron(); }, glut_wire_octahedron(), false);
  check(st, "glutSolidDodecahedron()", [] { glutSolidDodecahedron(); }, glut_solid_dodecahedron(), false);
  check(st, "glutWireDodecahedron()", [] { glutWireDodecahedron(); }, glut_wire_dodecahedron(), false);
  check(st, "glutSolidIcosahedron()", [] { glutSolidIcosahedron(); }, glut_solid_icosahedron(), false);
  check(st, "glutWireIcosahedron()", [] { glutWireIcosahedron(); }, glut_wire_icosahedron(), false);

  // Teapot: the first call in the process fixes the normals; later sizes only move positions.
  teapot_checks(st, {1.0, 0.5, 2.0, -1.0, 0.0, 1e-3, 100.0, 1.0});
}

int run_teapot_child(double first) {
  Stats st;
  std::printf("teapot, first call of the process with size %s:\n", num(first).c_str());
  teapot_checks(st, {first, 1.0, 0.25, first});
  std::printf("teapot child (first size %s): %d passed, %d failed\n", num(first).c_str(), st.passed, st.failed);
  return st.failed == 0 ? 0 : 1;
}

int spawn_self(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);
  pid_t pid = 0;
  if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool requested(const std::vector<std::string>& names, std::size_t from, const char* what) {
  for (std::size_t i = from; i < names.size(); ++i)
    if (names[i] == what) return true;
  return false;
}

std::string find_xvfb_run() {
#ifdef FL_XVFB_RUN_PATH
  if (access(FL_XVFB_RUN_PATH, X_OK) == 0) return FL_XVFB_RUN_PATH;
#endif
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= p.size()) {
    std::size_t end = p.find(':', start);
    if (end == std::string::npos) end = p.size();
    std::string cand = p.substr(start, end - start) + "/xvfb-run";
    if (end > start && access(cand.c_str(), X_OK) == 0) return cand;
    start = end + 1;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // keep our lines in order with freeglut's warnings
  // Step 1: put ourselves under a private Xvfb server.
  if (!std::getenv("FL_FIDELITY_UNDER_XVFB")) {
    const std::string xvfb = find_xvfb_run();
    if (xvfb.empty()) {
      std::fprintf(stderr,
                   "FAIL: freeglut_fidelity needs xvfb-run (Debian package 'xvfb') to give freeglut an X server, "
                   "and it was not found (not at configure time, not on PATH).\n");
      return 1;
    }
    setenv("FL_FIDELITY_UNDER_XVFB", "1", 1);
    std::vector<std::string> args = {xvfb, "-a", "-s", "-screen 0 640x480x24", "/proc/self/exe"};
    char self[4096];
    const ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
    if (len > 0) {
      self[len] = 0;
      args.back() = self;
    }
    for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
    std::vector<char*> xargv;
    for (auto& a : args) xargv.push_back(a.data());
    xargv.push_back(nullptr);
    execv(xvfb.c_str(), xargv.data());
    std::fprintf(stderr, "FAIL: could not run %s: %s\n", xvfb.c_str(), std::strerror(errno));
    return 1;
  }

  int gargc = 1;
  char* gargv[] = {argv[0], nullptr};
  glutInit(&gargc, gargv);
  glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
  glutInitWindowSize(64, 64);

  if (argc == 3 && std::strcmp(argv[1], "--teapot-first") == 0) {
    g_gl2_mode = Gl2Mode::Stub;
    glutCreateWindow("fl freeglut fidelity (teapot)");
    return run_teapot_child(std::strtod(argv[2], nullptr));
  }

  int failures = 0;
  Stats total;

  // Run 1: GL 2.0 entry points hidden, so fgInitGL2 leaves HasOpenGL20 = 0.
  std::size_t req0 = g_proc_requests.size();
  g_gl2_mode = Gl2Mode::Hide;
  glutCreateWindow("fl freeglut fidelity (GL 1.1 forced)");
  std::printf("window 1: %s, %s; GL 2.0 entry points hidden from freeglut\n",
              reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
              reinterpret_cast<const char*>(glGetString(GL_VERSION)));
  if (!requested(g_proc_requests, req0, "glGenBuffers")) {
    std::printf("FAIL: freeglut never looked up glGenBuffers; the GL 2.0 detection is not where expected\n");
    ++failures;
  }
  suite(total);

  // Run 2: GL 2.0 entry points available (recording stubs), so HasOpenGL20 = 1; freeglut must
  // still use the 1.1 client-array path because no vertex attribute locations were set.
  req0 = g_proc_requests.size();
  g_gl2_mode = Gl2Mode::Stub;
  glutCreateWindow("fl freeglut fidelity (GL 2.0 available)");
  std::printf("window 2: GL 2.0 entry points available to freeglut (HasOpenGL20 = 1)\n");
  for (const Gl2Stub& s : kGl2Stubs)
    if (!requested(g_proc_requests, req0, s.name)) {
      std::printf("FAIL: freeglut did not look up %s at window creation\n", s.name);
      ++failures;
    }
  suite(total);
  if (!g_gl2_calls.empty()) {
    std::printf("FAIL: freeglut called GL 2.0 functions (%s, ...)\n", g_gl2_calls.front().c_str());
    ++failures;
  }

  // Teapots whose first call in the process has another size: fresh processes.
  for (double first : {0.5, 2.0, -1.0, 0.0, 1e-3, 3.7, 100.0}) {
    const int rc = spawn_self({argv[0], "--teapot-first", fmt("%.17g", first)});
    if (rc != 0) {
      std::printf("FAIL: teapot child with first size %s exited with %d\n", num(first).c_str(), rc);
      ++failures;
    }
  }

  std::printf("\nfreeglut fidelity: %d shape calls bit-identical, %d different%s\n", total.passed, total.failed,
              failures ? ", plus failures above" : "");
  return (total.failed == 0 && failures == 0) ? 0 : 1;
}
