// The recording layer: a shared library preloaded (LD_PRELOAD) into a GLUT program by
// `fixedlight record`. It is the program's GLUT, headless, and stands in front of its GL:
//  * GLUT: glutCreateWindow makes an OSMesa context of the window's size (no X server);
//    glutMainLoop calls reshape once, then display, then drives the events file, the idle
//    function and the timers (on a virtual clock) until the frames asked for have ended, and
//    ends the program there whatever its main loop would do;
//  * GL: every call the scene language knows is recorded with the values the program passed
//    (ProgramStream turns them into the scene file) and then made in the OSMesa context, so that
//    the program's queries (glGet*, glGetError, glIsEnabled, ...) see real GL. Calls from GLU
//    arrive here too, since GLU calls GL.
//  * every other GL and GLUT function is a stub (record_stubs.h) that counts the call: the
//    recording then fails, naming each with its count.
//
// The parent tells it what to do through the environment (FL_RECORD_*) and hears back through a
// status file, one line per event, written as it happens so that a crash loses nothing:
//   unsupported<TAB>NAME          the first call of an unsupported function
//   error<TAB>MESSAGE             the recording cannot go on; the process exits with code 3
//   count<TAB>NAME<TAB>N          at the end: calls of each unsupported function
//   done<TAB>FRAMES               the scene file is complete
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <GL/freeglut_std.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fixedlight/scenes/events.h"
#include "fixedlight/scenes/glut_shapes.h"
#include "fixedlight/scenes/program_stream.h"
#include "call_table.h"
#include "record_stubs.h"

// freeglut_ext.h's values, which freeglut_std.h does not define.
constexpr int kUntilEventsEnd = 1 << 30;     // frames_wanted when the events file decides
constexpr int kGlutCoreProfile = 0x0001;    // GLUT_CORE_PROFILE
constexpr GLenum kGlutInitState = 0x007C;   // GLUT_INIT_STATE
constexpr GLenum kGlutVersion = 0x01FC;     // GLUT_VERSION

namespace fl::record {
namespace {

using scenes::Event;
using scenes::Fn;
using scenes::ProgramArg;

// ---------------------------------------------------------------- the one recording of this process

struct Timer {
  uint64_t due_ms;
  uint64_t order;
  void (*callback)(int);
  int value;
};

struct Recorder {
  bool active = false;        // FL_RECORD_OUTPUT is set: this process records
  std::string output, status_path, events_path, header;
  int frames_wanted = 1;      // stop once this many frames have ended (displays, at the latest)
  bool until_events_end = false;  // or once the last event (and its redisplay, or its wait) is done
  int first_frame = 0;
  FILE* status = nullptr;
  std::unique_ptr<scenes::ProgramStream> stream;
  std::map<std::string, uint64_t> unsupported;
  bool finished = false;

  // The window.
  int width = 300, height = 300;
  bool size_given = false;
  unsigned display_mode = GLUT_RGBA | GLUT_SINGLE;
  int windows = 0;
  bool drew = false;  // something has been cleared or drawn (the window size is fixed from then on)

  // OSMesa, opened privately so that its GL entry points never shadow the program's.
  void* osmesa = nullptr;
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;

  // Callbacks.
  void (*display)() = nullptr;
  void (*reshape)(int, int) = nullptr;
  void (*keyboard)(unsigned char, int, int) = nullptr;
  void (*keyboard_up)(unsigned char, int, int) = nullptr;
  void (*special)(int, int, int) = nullptr;
  void (*special_up)(int, int, int) = nullptr;
  void (*mouse)(int, int, int, int) = nullptr;
  void (*motion)(int, int) = nullptr;
  void (*passive)(int, int) = nullptr;
  void (*idle)() = nullptr;
  void (*visibility)(int) = nullptr;
  void (*entry)(int) = nullptr;
  void (*window_status)(int) = nullptr;
  std::vector<void (*)(int)> menus;  // by menu id - 1
  int current_menu = 0;
  std::vector<Timer> timers;
  uint64_t timer_order = 0;
  bool redisplay = false;
  uint64_t clock_ms = 0;  // the virtual clock of glutGet(GLUT_ELAPSED_TIME)
  int modifiers = 0;      // glutGetModifiers during an event
  int displays = 0;
};

Recorder& rec() {
  static Recorder* r = new Recorder;  // never destroyed: atexit handlers still use it
  return *r;
}

void status_line(const std::string& line) {
  Recorder& r = rec();
  if (!r.status) return;
  std::fputs((line + "\n").c_str(), r.status);
  std::fflush(r.status);
}

[[noreturn]] void fatal(const std::string& message) {
  status_line("error\t" + message);
  _exit(3);
}

void* osmesa_symbol(const char* name) {
  Recorder& r = rec();
  if (!r.osmesa) {
    r.osmesa = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
    if (!r.osmesa) r.osmesa = dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL);
    if (!r.osmesa) fatal(std::string("cannot load OSMesa (libOSMesa.so.8): ") + dlerror());
  }
  void* p = dlsym(r.osmesa, name);
  if (!p) fatal(std::string("OSMesa has no ") + name);
  return p;
}

// The real GL function, from OSMesa.
template <class F>
F real(const char* name) {
  void* p = osmesa_symbol(name);
  F f;
  std::memcpy(&f, &p, sizeof f);
  return f;
}

void finish_and_exit(int code);

// ---------------------------------------------------------------- recording

ProgramArg pa(GLdouble v) { return ProgramArg::r(v); }
ProgramArg pa(GLfloat v) { return ProgramArg::r(v); }
template <class T>
ProgramArg pa(const T* p) {
  return ProgramArg::p(p);
}
template <class T>
  requires std::is_integral_v<T>
ProgramArg pa(T v) {
  return ProgramArg::i(static_cast<int64_t>(v));
}

void record(Fn fn, std::initializer_list<ProgramArg> args) {
  Recorder& r = rec();
  if (!r.active || r.finished || !r.stream) return;
  if (scenes::detail::call_info(fn).flags & scenes::detail::kDraws) r.drew = true;
  try {
    r.stream->call(fn, args);
  } catch (const std::exception& e) {
    fatal(std::string(scenes::fn_name(fn)) + ": " + e.what());
  }
}

template <class F, class... A>
void forward(F f, Fn fn, A... a) {
  record(fn, {pa(a)...});
  f(a...);
}

// After a frame has ended: stop once the frames asked for are there.
void after_frame_end() {
  Recorder& r = rec();
  if (!r.active || r.finished || !r.stream) return;
  if (r.stream->done() || r.stream->frames_ended() >= r.frames_wanted) finish_and_exit(0);
}

// ---------------------------------------------------------------- the window

void make_context() {
  Recorder& r = rec();
  using Create = OSMesaContext (*)(GLenum, GLint, GLint, GLint, OSMesaContext);
  using MakeCurrent = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  const bool depth = r.display_mode & GLUT_DEPTH, stencil = r.display_mode & GLUT_STENCIL,
             accum = r.display_mode & GLUT_ACCUM;
  r.ctx = real<Create>("OSMesaCreateContextExt")(OSMESA_RGBA, depth ? 24 : 0, stencil ? 8 : 0, accum ? 16 : 0,
                                                  nullptr);
  if (!r.ctx) fatal("OSMesa could not create a context");
  r.buffer.assign(static_cast<std::size_t>(r.width) * r.height * 4, 0);
  if (!real<MakeCurrent>("OSMesaMakeCurrent")(r.ctx, r.buffer.data(), GL_UNSIGNED_BYTE, r.width, r.height))
    fatal("OSMesa could not make its context current");
}

// ---------------------------------------------------------------- GLUT shapes

// freeglut 3.4's GL 1.1 client-array path for one shape (glut_shapes.h), into the real context.
void draw_shape(const scenes::ShapeMesh& mesh) {
  static std::vector<std::unique_ptr<scenes::ShapeMesh>> kept;  // lists compiled now may draw them later
  if (mesh.draws.empty()) return;
  kept.push_back(std::make_unique<scenes::ShapeMesh>(mesh));
  const scenes::ShapeMesh& m = *kept.back();
  static auto enable = real<void (*)(GLenum)>("glEnableClientState");
  static auto disable = real<void (*)(GLenum)>("glDisableClientState");
  static auto vertex_pointer = real<void (*)(GLint, GLenum, GLsizei, const void*)>("glVertexPointer");
  static auto normal_pointer = real<void (*)(GLenum, GLsizei, const void*)>("glNormalPointer");
  static auto texcoord_pointer = real<void (*)(GLint, GLenum, GLsizei, const void*)>("glTexCoordPointer");
  static auto draw_arrays = real<void (*)(GLenum, GLint, GLsizei)>("glDrawArrays");
  static auto draw_elements = real<void (*)(GLenum, GLsizei, GLenum, const void*)>("glDrawElements");
  enable(GL_VERTEX_ARRAY);
  enable(GL_NORMAL_ARRAY);
  vertex_pointer(3, GL_FLOAT, 0, m.positions.data());
  normal_pointer(GL_FLOAT, 0, m.normals.data());
  if (!m.texcoords.empty()) {
    enable(GL_TEXTURE_COORD_ARRAY);
    texcoord_pointer(2, GL_FLOAT, 0, m.texcoords.data());
  }
  static std::vector<std::unique_ptr<std::vector<GLushort>>> indices;
  for (const scenes::ShapeDraw& d : m.draws) {
    if (d.indices.empty()) {
      draw_arrays(d.mode, static_cast<GLint>(d.first), static_cast<GLsizei>(d.count));
    } else {
      indices.push_back(std::make_unique<std::vector<GLushort>>(d.indices.begin(), d.indices.end()));
      draw_elements(d.mode, static_cast<GLsizei>(d.indices.size()), GL_UNSIGNED_SHORT, indices.back()->data());
    }
  }
  disable(GL_VERTEX_ARRAY);
  disable(GL_NORMAL_ARRAY);
  if (!m.texcoords.empty()) disable(GL_TEXTURE_COORD_ARRAY);
}

void shape(Fn fn, std::initializer_list<ProgramArg> args) {
  record(fn, args);
  scenes::Call c;
  c.fn = fn;
  for (const ProgramArg& a : args) {
    c.args[c.argc].integer = a.integer;
    c.args[c.argc].real = a.real;
    ++c.argc;
  }
  static double first_solid = NAN, first_wire = NAN;
  draw_shape(scenes::glut_shape(c, &first_solid, &first_wire));
}

// ---------------------------------------------------------------- the main loop

void call_display() {
  Recorder& r = rec();
  r.redisplay = false;
  if (!r.display) fatal("glutMainLoop: the program registered no display callback (glutDisplayFunc)");
  ++r.displays;
  r.display();
  after_frame_end();
  // A display that ended no frame still counts, so that a program that never flushes ends.
  if (r.displays >= r.frames_wanted + 1 + r.first_frame) finish_and_exit(0);
}

void run_event(Event e) {
  Recorder& r = rec();
  r.modifiers = e.modifiers;
  if (e.x < 0) e.x = r.width / 2;
  if (e.y < 0) e.y = r.height / 2;
  switch (e.kind) {
    case Event::Kind::Key: if (r.keyboard) r.keyboard(static_cast<unsigned char>(e.code), e.x, e.y); break;
    case Event::Kind::KeyUp: if (r.keyboard_up) r.keyboard_up(static_cast<unsigned char>(e.code), e.x, e.y); break;
    case Event::Kind::Special: if (r.special) r.special(e.code, e.x, e.y); break;
    case Event::Kind::SpecialUp: if (r.special_up) r.special_up(e.code, e.x, e.y); break;
    case Event::Kind::Mouse: if (r.mouse) r.mouse(e.code, e.state, e.x, e.y); break;
    case Event::Kind::Motion: if (r.motion) r.motion(e.x, e.y); break;
    case Event::Kind::Passive: if (r.passive) r.passive(e.x, e.y); break;
    case Event::Kind::Menu:
      if (r.current_menu > 0 && static_cast<std::size_t>(r.current_menu) <= r.menus.size() &&
          r.menus[r.current_menu - 1])
        r.menus[r.current_menu - 1](e.code);
      break;
    case Event::Kind::Wait: break;  // the main loop runs the program through it
  }
  r.modifiers = 0;
}

// The timer that fires next (the earliest due, the first registered among equals), or none.
std::vector<Timer>::iterator next_timer() {
  Recorder& r = rec();
  return std::min_element(r.timers.begin(), r.timers.end(), [](const Timer& a, const Timer& b) {
    return a.due_ms != b.due_ms ? a.due_ms < b.due_ms : a.order < b.order;
  });
}

// Fires the next timer if it is due by `limit` (the clock moves on to its time).
bool fire_next_timer(uint64_t limit = UINT64_MAX) {
  Recorder& r = rec();
  if (r.timers.empty()) return false;
  const auto it = next_timer();
  if (it->due_ms > limit) return false;
  const Timer t = *it;
  r.timers.erase(it);
  r.clock_ms = std::max(r.clock_ms, t.due_ms);
  t.callback(t.value);
  return true;
}

[[noreturn]] void main_loop() {
  Recorder& r = rec();
  if (r.windows == 0) fatal("glutMainLoop: the program created no window (glutCreateWindow)");
  std::vector<Event> events;
  if (!r.events_path.empty()) {
    try {
      events = scenes::load_events(r.events_path).events;
    } catch (const std::exception& e) {
      fatal(e.what());
    }
  }
  if (r.visibility) r.visibility(GLUT_VISIBLE);
  if (r.window_status) r.window_status(GLUT_FULLY_RETAINED);
  // freeglut: the first reshape, then a redisplay; without a reshape callback, glViewport.
  if (r.reshape) r.reshape(r.width, r.height);
  else glViewport(0, 0, r.width, r.height);
  r.redisplay = true;
  std::size_t next_event = 0;
  int idle_without_display = 0;
  // A `wait MS` event: until the clock reaches wait_until the program runs as it would with no
  // input: timers fire when due, the idle function runs, and the frames they ask for are drawn.
  bool waiting = false;
  uint64_t wait_until = 0;
  const auto run_idle = [&] {
    r.idle();
    if (!r.redisplay) {
      r.clock_ms += 1;
      if (++idle_without_display > 100000) {
        status_line("note\tthe idle function ran 100000 times without asking for a redisplay");
        finish_and_exit(0);
      }
    }
  };
  // A click's press and release arrive together, as X delivers them to freeglut before it
  // redisplays: no redisplay between them.
  bool hold = false;
  for (;;) {
    if (r.redisplay && !hold) {
      call_display();
      r.clock_ms += 16;  // a frame of a 60 Hz display
      idle_without_display = 0;
      continue;
    }
    hold = false;
    if (waiting) {
      if (fire_next_timer(r.clock_ms)) continue;
      if (r.clock_ms >= wait_until) {
        waiting = false;
      } else if (r.idle) {
        run_idle();
      } else {
        // Nothing runs before the next timer or the end of the wait: the clock jumps there.
        r.clock_ms = r.timers.empty() ? wait_until : std::min(wait_until, std::max(r.clock_ms, next_timer()->due_ms));
      }
      continue;
    }
    if (r.until_events_end && next_event == events.size()) finish_and_exit(0);
    if (next_event < events.size()) {
      const Event& e = events[next_event++];
      if (e.kind == Event::Kind::Wait) {
        waiting = true;
        wait_until = r.clock_ms + static_cast<uint64_t>(e.code);
        continue;
      }
      run_event(e);
      if (e.redisplay) r.redisplay = true;  // each event is followed by a redisplay
      else hold = true;
      continue;
    }
    if (r.idle) {
      run_idle();
      continue;
    }
    if (fire_next_timer()) continue;
    finish_and_exit(0);  // nothing left that would draw again: the program would wait forever
  }
}

// ---------------------------------------------------------------- finishing

void finish_and_exit(int code) {
  Recorder& r = rec();
  if (r.finished) _exit(code);
  r.finished = true;
  for (const auto& [name, n] : r.unsupported) status_line("count\t" + name + "\t" + std::to_string(n));
  if (r.idle || !r.timers.empty()) status_line("animated");
  if (r.stream && r.windows == 0) {
    status_line("error\tthe program ended without creating a GLUT window (glutCreateWindow): it drew nothing");
  } else if (r.stream && r.displays == 0 && r.stream->frames_ended() == 0) {
    status_line("error\tthe program ended before it drew a frame (glutMainLoop never called its display function)");
  } else if (r.stream) {
    std::string text;
    try {
      text = r.stream->finish();
    } catch (const std::exception& e) {
      fatal(e.what());
    }
    std::ofstream out(r.output, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) fatal("cannot write " + r.output);
    status_line("done\t" + std::to_string(r.stream->frames_ended()));
  } else {
    status_line("error\tthe program made no GLUT window and drew nothing");
  }
  std::fflush(nullptr);
  _exit(code);
}

void at_exit() {
  Recorder& r = rec();
  if (r.active && !r.finished) finish_and_exit(0);
}

void begin_recording() {
  Recorder& r = rec();
  if (r.stream || !r.active || r.finished) return;
  // The first process of the command that starts GLUT records (a shell or `timeout` in front of
  // the program loads this library too, and the program's own children inherit it).
  const int claim = ::open((r.output + ".claim").c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0600);
  if (claim < 0) {
    r.active = false;
    return;
  }
  ::close(claim);
  if (!r.status_path.empty()) r.status = std::fopen(r.status_path.c_str(), "a");
  status_line("started\t" + std::to_string(getpid()));
  scenes::StreamOptions o;
  o.header = r.header;
  o.first_frame = r.first_frame;
  o.last_frame = r.frames_wanted - 1;
  r.stream = std::make_unique<scenes::ProgramStream>(o);
  std::atexit(at_exit);
}

// Reads the parent's instructions when the library is loaded.
__attribute__((constructor)) void load() {
  Recorder& r = rec();
  const char* out = std::getenv("FL_RECORD_OUTPUT");
  if (!out) return;
  r.active = true;
  r.output = out;
  if (const char* s = std::getenv("FL_RECORD_STATUS")) r.status_path = s;
  if (const char* e = std::getenv("FL_RECORD_EVENTS")) r.events_path = e;
  if (const char* h = std::getenv("FL_RECORD_HEADER")) r.header = h;
  if (const char* f = std::getenv("FL_RECORD_FRAMES")) {
    // 0: every frame until the events file has been played through.
    r.frames_wanted = std::atoi(f) > 0 ? std::atoi(f) : kUntilEventsEnd;
    r.until_events_end = std::atoi(f) <= 0;
  }
  if (const char* f = std::getenv("FL_RECORD_FIRST_FRAME")) r.first_frame = std::max(0, std::atoi(f));
}

}  // namespace

long unsupported(const char* name) {
  Recorder& r = rec();
  if (r.active && r.unsupported[name]++ == 0) status_line(std::string("unsupported\t") + name);
  return 0;
}

}  // namespace fl::record

using fl::record::forward;
using fl::record::pa;
using fl::record::real;
using fl::record::rec;
using fl::scenes::Fn;

// Everything below is the program's GL and GLUT: exported.
#pragma GCC visibility push(default)

// One line per recorded GL function: record it, then make the same call in OSMesa.
#define FL_REC(name, fn, PARAMS, ...)                                                 \
  extern "C" void GLAPIENTRY name PARAMS {                                            \
    static const auto f = real<void(GLAPIENTRY*) PARAMS>(#name);                      \
    forward(f, Fn::fn __VA_OPT__(, ) __VA_ARGS__);                                    \
  }
// Functions that only ask: made in OSMesa, not recorded.
#define FL_ASK(ret, name, PARAMS, ...)                                                \
  extern "C" ret GLAPIENTRY name PARAMS {                                             \
    static const auto f = real<ret(GLAPIENTRY*) PARAMS>(#name);                       \
    return f(__VA_ARGS__);                                                            \
  }

// ---- lighting
FL_REC(glMaterialf, Materialf, (GLenum a, GLenum b, GLfloat c), a, b, c)
FL_REC(glMateriali, Materiali, (GLenum a, GLenum b, GLint c), a, b, c)
FL_REC(glMaterialfv, Materialfv, (GLenum a, GLenum b, const GLfloat* c), a, b, c)
FL_REC(glMaterialiv, Materialiv, (GLenum a, GLenum b, const GLint* c), a, b, c)
FL_REC(glLightf, Lightf, (GLenum a, GLenum b, GLfloat c), a, b, c)
FL_REC(glLighti, Lighti, (GLenum a, GLenum b, GLint c), a, b, c)
FL_REC(glLightfv, Lightfv, (GLenum a, GLenum b, const GLfloat* c), a, b, c)
FL_REC(glLightiv, Lightiv, (GLenum a, GLenum b, const GLint* c), a, b, c)
FL_REC(glLightModelf, LightModelf, (GLenum a, GLfloat b), a, b)
FL_REC(glLightModeli, LightModeli, (GLenum a, GLint b), a, b)
FL_REC(glLightModelfv, LightModelfv, (GLenum a, const GLfloat* b), a, b)
FL_REC(glLightModeliv, LightModeliv, (GLenum a, const GLint* b), a, b)
FL_REC(glColorMaterial, ColorMaterial, (GLenum a, GLenum b), a, b)
// ---- state
FL_REC(glEnable, Enable, (GLenum a), a)
FL_REC(glDisable, Disable, (GLenum a), a)
FL_REC(glShadeModel, ShadeModel, (GLenum a), a)
FL_REC(glFrontFace, FrontFace, (GLenum a), a)
FL_REC(glCullFace, CullFace, (GLenum a), a)
FL_REC(glPolygonMode, PolygonMode, (GLenum a, GLenum b), a, b)
FL_REC(glDepthFunc, DepthFunc, (GLenum a), a)
FL_REC(glDepthMask, DepthMask, (GLboolean a), a)
FL_REC(glClear, Clear, (GLbitfield a), a)
FL_REC(glClearColor, ClearColor, (GLclampf a, GLclampf b, GLclampf c, GLclampf d), a, b, c, d)
FL_REC(glClearDepth, ClearDepth, (GLclampd a), a)
FL_REC(glViewport, Viewport, (GLint a, GLint b, GLsizei c, GLsizei d), a, b, c, d)
FL_REC(glDepthRange, DepthRange, (GLclampd a, GLclampd b), a, b)
FL_REC(glPointSize, PointSize, (GLfloat a), a)
FL_REC(glLineWidth, LineWidth, (GLfloat a), a)
// ---- matrices
FL_REC(glMatrixMode, MatrixMode, (GLenum a), a)
FL_REC(glLoadIdentity, LoadIdentity, (void))
FL_REC(glLoadMatrixf, LoadMatrixf, (const GLfloat* a), a)
FL_REC(glLoadMatrixd, LoadMatrixd, (const GLdouble* a), a)
FL_REC(glMultMatrixf, MultMatrixf, (const GLfloat* a), a)
FL_REC(glMultMatrixd, MultMatrixd, (const GLdouble* a), a)
FL_REC(glPushMatrix, PushMatrix, (void))
FL_REC(glPopMatrix, PopMatrix, (void))
FL_REC(glRotatef, Rotatef, (GLfloat a, GLfloat b, GLfloat c, GLfloat d), a, b, c, d)
FL_REC(glRotated, Rotated, (GLdouble a, GLdouble b, GLdouble c, GLdouble d), a, b, c, d)
FL_REC(glTranslatef, Translatef, (GLfloat a, GLfloat b, GLfloat c), a, b, c)
FL_REC(glTranslated, Translated, (GLdouble a, GLdouble b, GLdouble c), a, b, c)
FL_REC(glScalef, Scalef, (GLfloat a, GLfloat b, GLfloat c), a, b, c)
FL_REC(glScaled, Scaled, (GLdouble a, GLdouble b, GLdouble c), a, b, c)
FL_REC(glFrustum, Frustum, (GLdouble a, GLdouble b, GLdouble c, GLdouble d, GLdouble e, GLdouble g), a, b, c, d, e, g)
FL_REC(glOrtho, Ortho, (GLdouble a, GLdouble b, GLdouble c, GLdouble d, GLdouble e, GLdouble g), a, b, c, d, e, g)
// ---- immediate mode
FL_REC(glBegin, Begin, (GLenum a), a)
FL_REC(glEnd, End, (void))
FL_REC(glVertex2f, Vertex2f, (GLfloat a, GLfloat b), a, b)
FL_REC(glVertex2d, Vertex2d, (GLdouble a, GLdouble b), a, b)
FL_REC(glVertex3f, Vertex3f, (GLfloat a, GLfloat b, GLfloat c), a, b, c)
FL_REC(glVertex3d, Vertex3d, (GLdouble a, GLdouble b, GLdouble c), a, b, c)
FL_REC(glVertex4f, Vertex4f, (GLfloat a, GLfloat b, GLfloat c, GLfloat d), a, b, c, d)
FL_REC(glVertex4d, Vertex4d, (GLdouble a, GLdouble b, GLdouble c, GLdouble d), a, b, c, d)
FL_REC(glVertex2fv, Vertex2fv, (const GLfloat* a), a)
FL_REC(glVertex2dv, Vertex2dv, (const GLdouble* a), a)
FL_REC(glVertex3fv, Vertex3fv, (const GLfloat* a), a)
FL_REC(glVertex3dv, Vertex3dv, (const GLdouble* a), a)
FL_REC(glVertex4fv, Vertex4fv, (const GLfloat* a), a)
FL_REC(glVertex4dv, Vertex4dv, (const GLdouble* a), a)
FL_REC(glRectf, Rectf, (GLfloat a, GLfloat b, GLfloat c, GLfloat d), a, b, c, d)
FL_REC(glRectd, Rectd, (GLdouble a, GLdouble b, GLdouble c, GLdouble d), a, b, c, d)
FL_REC(glRecti, Recti, (GLint a, GLint b, GLint c, GLint d), a, b, c, d)
FL_REC(glNormal3f, Normal3f, (GLfloat a, GLfloat b, GLfloat c), a, b, c)
FL_REC(glNormal3d, Normal3d, (GLdouble a, GLdouble b, GLdouble c), a, b, c)
FL_REC(glNormal3fv, Normal3fv, (const GLfloat* a), a)
FL_REC(glNormal3dv, Normal3dv, (const GLdouble* a), a)
FL_REC(glColor3f, Color3f, (GLfloat a, GLfloat b, GLfloat c), a, b, c)
FL_REC(glColor3d, Color3d, (GLdouble a, GLdouble b, GLdouble c), a, b, c)
FL_REC(glColor3ub, Color3ub, (GLubyte a, GLubyte b, GLubyte c), a, b, c)
FL_REC(glColor4f, Color4f, (GLfloat a, GLfloat b, GLfloat c, GLfloat d), a, b, c, d)
FL_REC(glColor4d, Color4d, (GLdouble a, GLdouble b, GLdouble c, GLdouble d), a, b, c, d)
FL_REC(glColor4ub, Color4ub, (GLubyte a, GLubyte b, GLubyte c, GLubyte d), a, b, c, d)
FL_REC(glColor3fv, Color3fv, (const GLfloat* a), a)
FL_REC(glColor3dv, Color3dv, (const GLdouble* a), a)
FL_REC(glColor3ubv, Color3ubv, (const GLubyte* a), a)
FL_REC(glColor4fv, Color4fv, (const GLfloat* a), a)
FL_REC(glColor4dv, Color4dv, (const GLdouble* a), a)
FL_REC(glColor4ubv, Color4ubv, (const GLubyte* a), a)
// ---- client arrays
FL_REC(glVertexPointer, VertexPointer, (GLint a, GLenum b, GLsizei c, const GLvoid* d), a, b, c, d)
FL_REC(glNormalPointer, NormalPointer, (GLenum a, GLsizei b, const GLvoid* c), a, b, c)
FL_REC(glColorPointer, ColorPointer, (GLint a, GLenum b, GLsizei c, const GLvoid* d), a, b, c, d)
FL_REC(glTexCoordPointer, TexCoordPointer, (GLint a, GLenum b, GLsizei c, const GLvoid* d), a, b, c, d)
FL_REC(glEnableClientState, EnableClientState, (GLenum a), a)
FL_REC(glDisableClientState, DisableClientState, (GLenum a), a)
FL_REC(glDrawArrays, DrawArrays, (GLenum a, GLint b, GLsizei c), a, b, c)
FL_REC(glDrawElements, DrawElements, (GLenum a, GLsizei b, GLenum c, const GLvoid* d), a, b, c, d)
FL_REC(glArrayElement, ArrayElement, (GLint a), a)
// ---- accepted, not modelled
FL_REC(glHint, Hint, (GLenum a, GLenum b), a, b)
FL_REC(glDrawBuffer, DrawBuffer, (GLenum a), a)
FL_REC(glReadBuffer, ReadBuffer, (GLenum a), a)
FL_REC(glPixelStorei, PixelStorei, (GLenum a, GLint b), a, b)
FL_REC(glPixelStoref, PixelStoref, (GLenum a, GLfloat b), a, b)
FL_REC(glClearIndex, ClearIndex, (GLfloat a), a)
FL_REC(glTexCoord1f, TexCoord1f, (GLfloat a), a)
FL_REC(glTexCoord2f, TexCoord2f, (GLfloat a, GLfloat b), a, b)
FL_REC(glTexCoord3f, TexCoord3f, (GLfloat a, GLfloat b, GLfloat c), a, b, c)
FL_REC(glTexCoord4f, TexCoord4f, (GLfloat a, GLfloat b, GLfloat c, GLfloat d), a, b, c, d)
FL_REC(glTexCoord1d, TexCoord1d, (GLdouble a), a)
FL_REC(glTexCoord2d, TexCoord2d, (GLdouble a, GLdouble b), a, b)
FL_REC(glTexCoord3d, TexCoord3d, (GLdouble a, GLdouble b, GLdouble c), a, b, c)
FL_REC(glTexCoord4d, TexCoord4d, (GLdouble a, GLdouble b, GLdouble c, GLdouble d), a, b, c, d)
FL_REC(glTexCoord1fv, TexCoord1fv, (const GLfloat* a), a)
FL_REC(glTexCoord2fv, TexCoord2fv, (const GLfloat* a), a)
FL_REC(glTexCoord3fv, TexCoord3fv, (const GLfloat* a), a)
FL_REC(glTexCoord4fv, TexCoord4fv, (const GLfloat* a), a)
FL_REC(glTexCoord1dv, TexCoord1dv, (const GLdouble* a), a)
FL_REC(glTexCoord2dv, TexCoord2dv, (const GLdouble* a), a)
FL_REC(glTexCoord3dv, TexCoord3dv, (const GLdouble* a), a)
FL_REC(glTexCoord4dv, TexCoord4dv, (const GLdouble* a), a)
FL_REC(glBlendFunc, BlendFunc, (GLenum a, GLenum b), a, b)
FL_REC(glAlphaFunc, AlphaFunc, (GLenum a, GLclampf b), a, b)
FL_REC(glFogf, Fogf, (GLenum a, GLfloat b), a, b)
FL_REC(glFogi, Fogi, (GLenum a, GLint b), a, b)
FL_REC(glFogfv, Fogfv, (GLenum a, const GLfloat* b), a, b)
FL_REC(glFogiv, Fogiv, (GLenum a, const GLint* b), a, b)
FL_REC(glLineStipple, LineStipple, (GLint a, GLushort b), a, b)
FL_REC(glPolygonStipple, PolygonStipple, (const GLubyte* a), a)
FL_REC(glPolygonOffset, PolygonOffset, (GLfloat a, GLfloat b), a, b)
FL_REC(glColorMask, ColorMask, (GLboolean a, GLboolean b, GLboolean c, GLboolean d), a, b, c, d)
FL_REC(glStencilFunc, StencilFunc, (GLenum a, GLint b, GLuint c), a, b, c)
FL_REC(glStencilOp, StencilOp, (GLenum a, GLenum b, GLenum c), a, b, c)
FL_REC(glStencilMask, StencilMask, (GLuint a), a)
FL_REC(glClearStencil, ClearStencil, (GLint a), a)
FL_REC(glScissor, Scissor, (GLint a, GLint b, GLsizei c, GLsizei d), a, b, c, d)
FL_REC(glLogicOp, LogicOp, (GLenum a), a)
FL_REC(glClipPlane, ClipPlane, (GLenum a, const GLdouble* b), a, b)
FL_REC(glTexEnvf, TexEnvf, (GLenum a, GLenum b, GLfloat c), a, b, c)
FL_REC(glTexEnvi, TexEnvi, (GLenum a, GLenum b, GLint c), a, b, c)
FL_REC(glTexEnvfv, TexEnvfv, (GLenum a, GLenum b, const GLfloat* c), a, b, c)
FL_REC(glTexEnviv, TexEnviv, (GLenum a, GLenum b, const GLint* c), a, b, c)
FL_REC(glTexParameterf, TexParameterf, (GLenum a, GLenum b, GLfloat c), a, b, c)
FL_REC(glTexParameteri, TexParameteri, (GLenum a, GLenum b, GLint c), a, b, c)
FL_REC(glTexParameterfv, TexParameterfv, (GLenum a, GLenum b, const GLfloat* c), a, b, c)
FL_REC(glTexParameteriv, TexParameteriv, (GLenum a, GLenum b, const GLint* c), a, b, c)
FL_REC(glTexGeni, TexGeni, (GLenum a, GLenum b, GLint c), a, b, c)
FL_REC(glTexGenf, TexGenf, (GLenum a, GLenum b, GLfloat c), a, b, c)
FL_REC(glTexGend, TexGend, (GLenum a, GLenum b, GLdouble c), a, b, c)
FL_REC(glTexGeniv, TexGeniv, (GLenum a, GLenum b, const GLint* c), a, b, c)
FL_REC(glTexGenfv, TexGenfv, (GLenum a, GLenum b, const GLfloat* c), a, b, c)
FL_REC(glTexGendv, TexGendv, (GLenum a, GLenum b, const GLdouble* c), a, b, c)
FL_REC(glBindTexture, BindTexture, (GLenum a, GLuint b), a, b)
FL_REC(glDeleteTextures, DeleteTextures, (GLsizei a, const GLuint* b), a, b)
FL_REC(glTexImage1D, TexImage1D, (GLenum a, GLint b, GLint c, GLsizei d, GLint e, GLenum g, GLenum h, const GLvoid* i),
       a, b, c, d, e, g, h, i)
FL_REC(glTexImage2D, TexImage2D,
       (GLenum a, GLint b, GLint c, GLsizei d, GLsizei e, GLint g, GLenum h, GLenum i, const GLvoid* j), a, b, c, d, e,
       g, h, i, j)

// ---- frame ends: glFlush and glFinish end a frame in a single-buffered window
extern "C" void GLAPIENTRY glFlush(void) {
  static const auto f = real<void(GLAPIENTRY*)(void)>("glFlush");
  forward(f, Fn::Flush);
  fl::record::after_frame_end();
}
extern "C" void GLAPIENTRY glFinish(void) {
  static const auto f = real<void(GLAPIENTRY*)(void)>("glFinish");
  forward(f, Fn::Finish);
  fl::record::after_frame_end();
}

// ---- display lists: compiled and executed in OSMesa too, expanded in the scene
extern "C" void GLAPIENTRY glNewList(GLuint list, GLenum mode) {
  static const auto f = real<void(GLAPIENTRY*)(GLuint, GLenum)>("glNewList");
  if (auto& r = rec(); r.stream) r.stream->new_list(list, mode);
  f(list, mode);
}
extern "C" void GLAPIENTRY glEndList(void) {
  static const auto f = real<void(GLAPIENTRY*)(void)>("glEndList");
  if (auto& r = rec(); r.stream) r.stream->end_list();
  f();
}
extern "C" void GLAPIENTRY glCallList(GLuint list) {
  static const auto f = real<void(GLAPIENTRY*)(GLuint)>("glCallList");
  if (auto& r = rec(); r.stream) {
    try {
      r.stream->call_list(list);
    } catch (const std::exception& e) {
      fl::record::fatal(std::string("glCallList: ") + e.what());
    }
  }
  f(list);
}
extern "C" void GLAPIENTRY glCallLists(GLsizei n, GLenum type, const GLvoid* lists) {
  static const auto f = real<void(GLAPIENTRY*)(GLsizei, GLenum, const GLvoid*)>("glCallLists");
  if (auto& r = rec(); r.stream) {
    try {
      r.stream->call_lists(n, type, {lists, fl::scenes::Memory::kUnbounded, {}});
    } catch (const std::exception& e) {
      fl::record::fatal(std::string("glCallLists: ") + e.what());
    }
  }
  f(n, type, lists);
}
extern "C" void GLAPIENTRY glListBase(GLuint base) {
  static const auto f = real<void(GLAPIENTRY*)(GLuint)>("glListBase");
  if (auto& r = rec(); r.stream) r.stream->list_base(base);
  f(base);
}
extern "C" void GLAPIENTRY glDeleteLists(GLuint list, GLsizei range) {
  static const auto f = real<void(GLAPIENTRY*)(GLuint, GLsizei)>("glDeleteLists");
  if (auto& r = rec(); r.stream) r.stream->delete_lists(list, range);
  f(list, range);
}
FL_ASK(GLuint, glGenLists, (GLsizei range), range)
FL_ASK(GLboolean, glIsList, (GLuint list), list)

// ---- queries: answered by OSMesa, not recorded
FL_ASK(GLenum, glGetError, (void))
FL_ASK(const GLubyte*, glGetString, (GLenum a), a)
FL_ASK(void, glGetBooleanv, (GLenum a, GLboolean* b), a, b)
FL_ASK(void, glGetIntegerv, (GLenum a, GLint* b), a, b)
FL_ASK(void, glGetFloatv, (GLenum a, GLfloat* b), a, b)
FL_ASK(void, glGetDoublev, (GLenum a, GLdouble* b), a, b)
FL_ASK(GLboolean, glIsEnabled, (GLenum a), a)
FL_ASK(void, glGetLightfv, (GLenum a, GLenum b, GLfloat* c), a, b, c)
FL_ASK(void, glGetLightiv, (GLenum a, GLenum b, GLint* c), a, b, c)
FL_ASK(void, glGetMaterialfv, (GLenum a, GLenum b, GLfloat* c), a, b, c)
FL_ASK(void, glGetMaterialiv, (GLenum a, GLenum b, GLint* c), a, b, c)
FL_ASK(void, glGetPointerv, (GLenum a, GLvoid** b), a, b)
FL_ASK(void, glGetClipPlane, (GLenum a, GLdouble* b), a, b)
FL_ASK(void, glGetTexEnvfv, (GLenum a, GLenum b, GLfloat* c), a, b, c)
FL_ASK(void, glGetTexEnviv, (GLenum a, GLenum b, GLint* c), a, b, c)
FL_ASK(void, glGetTexParameterfv, (GLenum a, GLenum b, GLfloat* c), a, b, c)
FL_ASK(void, glGetTexParameteriv, (GLenum a, GLenum b, GLint* c), a, b, c)
FL_ASK(void, glGetTexLevelParameterfv, (GLenum a, GLint b, GLenum c, GLfloat* d), a, b, c, d)
FL_ASK(void, glGetTexLevelParameteriv, (GLenum a, GLint b, GLenum c, GLint* d), a, b, c, d)
FL_ASK(void, glGetTexGenfv, (GLenum a, GLenum b, GLfloat* c), a, b, c)
FL_ASK(void, glGetTexGeniv, (GLenum a, GLenum b, GLint* c), a, b, c)
FL_ASK(void, glGetTexGendv, (GLenum a, GLenum b, GLdouble* c), a, b, c)
FL_ASK(GLboolean, glIsTexture, (GLuint a), a)
FL_ASK(void, glGenTextures, (GLsizei a, GLuint* b), a, b)  // names only; glBindTexture creates the texture
FL_ASK(void, glReadPixels, (GLint a, GLint b, GLsizei c, GLsizei d, GLenum e, GLenum g, GLvoid* h), a, b, c, d, e, g, h)

// ---- the extension loaders: the recording layer's own functions, by name
extern "C" void* fl_record_lookup(const char* name) {
  static void* self = [] {
    Dl_info info;
    dladdr(reinterpret_cast<void*>(&fl_record_lookup), &info);
    return dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD);
  }();
  return self ? dlsym(self, name) : nullptr;
}
extern "C" void* glXGetProcAddress(const GLubyte* name) { return fl_record_lookup(reinterpret_cast<const char*>(name)); }
extern "C" void* glXGetProcAddressARB(const GLubyte* name) { return fl_record_lookup(reinterpret_cast<const char*>(name)); }
extern "C" void* glutGetProcAddress(const char* name) { return fl_record_lookup(name); }

// ---------------------------------------------------------------- GLUT

extern "C" {

void FGAPIENTRY glutInit(int*, char**) { fl::record::begin_recording(); }
void FGAPIENTRY glutInitWindowSize(int w, int h) {
  auto& r = rec();
  if (w > 0 && h > 0) {  // freeglut ignores non-positive sizes
    r.width = w;
    r.height = h;
    r.size_given = true;
  }
}
void FGAPIENTRY glutInitWindowPosition(int, int) {}
void FGAPIENTRY glutInitDisplayMode(unsigned int mode) { rec().display_mode = mode; }
void FGAPIENTRY glutInitDisplayString(const char*) {}
void FGAPIENTRY glutInitContextVersion(int major, int) {
  if (major >= 3) fl::record::unsupported("glutInitContextVersion (a GL 3 or later context)");
}
void FGAPIENTRY glutInitContextFlags(int) {}
void FGAPIENTRY glutInitContextProfile(int profile) {
  if (profile == kGlutCoreProfile) fl::record::unsupported("glutInitContextProfile(GLUT_CORE_PROFILE)");
}
void FGAPIENTRY glutSetOption(GLenum, int) {}

int FGAPIENTRY glutCreateWindow(const char*) {
  auto& r = rec();
  fl::record::begin_recording();
  if (r.windows++ > 0) {
    fl::record::unsupported("glutCreateWindow (a second window)");
    return r.windows;
  }
  fl::record::make_context();
  if (r.stream) r.stream->window(r.width, r.height, r.display_mode);
  // freeglut 3.4 (fgOpenWindow) points a single-buffered window's drawing and reading at the
  // front buffer: GL calls of the program's GLUT, as a trace of it holds them.
  if (!(r.display_mode & GLUT_DOUBLE)) {
    glDrawBuffer(GL_FRONT);
    glReadBuffer(GL_FRONT);
  }
  return 1;
}
int FGAPIENTRY glutCreateSubWindow(int, int, int, int, int) {
  fl::record::unsupported("glutCreateSubWindow");
  return 2;
}
void FGAPIENTRY glutDestroyWindow(int) { fl::record::finish_and_exit(0); }
void FGAPIENTRY glutSetWindow(int) {}
int FGAPIENTRY glutGetWindow(void) { return rec().windows > 0 ? 1 : 0; }
void FGAPIENTRY glutSetWindowTitle(const char*) {}
void FGAPIENTRY glutSetIconTitle(const char*) {}
void FGAPIENTRY glutReshapeWindow(int w, int h) {
  auto& r = rec();
  if (w == r.width && h == r.height) return;
  // Before anything is drawn the window can still take its size (freeglut applies it before
  // the first display); later it would change the scene's fixed window.
  if (!r.drew && r.stream && w > 0 && h > 0) {
    r.width = w;
    r.height = h;
    fl::record::make_context();
    r.stream->window(w, h, r.display_mode);
    return;
  }
  fl::record::unsupported("glutReshapeWindow (after the first frame)");
}
void FGAPIENTRY glutPositionWindow(int, int) {}
void FGAPIENTRY glutShowWindow(void) {}
void FGAPIENTRY glutHideWindow(void) {}
void FGAPIENTRY glutIconifyWindow(void) {}
void FGAPIENTRY glutPushWindow(void) {}
void FGAPIENTRY glutPopWindow(void) {}
void FGAPIENTRY glutFullScreen(void) {}
void FGAPIENTRY glutLeaveFullScreen(void) {}
void FGAPIENTRY glutFullScreenToggle(void) {}
void FGAPIENTRY glutPostRedisplay(void) { rec().redisplay = true; }
void FGAPIENTRY glutPostWindowRedisplay(int) { rec().redisplay = true; }
void FGAPIENTRY glutSwapBuffers(void) {
  // freeglut 3.4: glFlush(), then glXSwapBuffers for a double-buffered window. What GL sees of a
  // single-buffered window's swap is the flush alone, as in an apitrace trace.
  auto& r = rec();
  static const auto flush = real<void(GLAPIENTRY*)(void)>("glFlush");
  flush();
  fl::record::record((r.display_mode & GLUT_DOUBLE) ? Fn::glutSwapBuffers : Fn::Flush, {});
  fl::record::after_frame_end();
}
void FGAPIENTRY glutWarpPointer(int, int) {}
void FGAPIENTRY glutSetCursor(int) {}
void FGAPIENTRY glutReportErrors(void) {}
void FGAPIENTRY glutIgnoreKeyRepeat(int) {}
void FGAPIENTRY glutSetKeyRepeat(int) {}

void FGAPIENTRY glutDisplayFunc(void (*f)(void)) { rec().display = f; }
void FGAPIENTRY glutReshapeFunc(void (*f)(int, int)) { rec().reshape = f; }
void FGAPIENTRY glutKeyboardFunc(void (*f)(unsigned char, int, int)) { rec().keyboard = f; }
void FGAPIENTRY glutKeyboardUpFunc(void (*f)(unsigned char, int, int)) { rec().keyboard_up = f; }
void FGAPIENTRY glutSpecialFunc(void (*f)(int, int, int)) { rec().special = f; }
void FGAPIENTRY glutSpecialUpFunc(void (*f)(int, int, int)) { rec().special_up = f; }
void FGAPIENTRY glutMouseFunc(void (*f)(int, int, int, int)) { rec().mouse = f; }
void FGAPIENTRY glutMotionFunc(void (*f)(int, int)) { rec().motion = f; }
void FGAPIENTRY glutPassiveMotionFunc(void (*f)(int, int)) { rec().passive = f; }
void FGAPIENTRY glutIdleFunc(void (*f)(void)) { rec().idle = f; }
void FGAPIENTRY glutVisibilityFunc(void (*f)(int)) { rec().visibility = f; }
void FGAPIENTRY glutEntryFunc(void (*f)(int)) { rec().entry = f; }
void FGAPIENTRY glutWindowStatusFunc(void (*f)(int)) { rec().window_status = f; }
void FGAPIENTRY glutCloseFunc(void (*)(void)) {}
void FGAPIENTRY glutWMCloseFunc(void (*)(void)) {}
void FGAPIENTRY glutMenuStateFunc(void (*)(int)) {}
void FGAPIENTRY glutMenuStatusFunc(void (*)(int, int, int)) {}
void FGAPIENTRY glutMouseWheelFunc(void (*)(int, int, int, int)) {}
void FGAPIENTRY glutSpaceballMotionFunc(void (*)(int, int, int)) {}
void FGAPIENTRY glutSpaceballRotateFunc(void (*)(int, int, int)) {}
void FGAPIENTRY glutSpaceballButtonFunc(void (*)(int, int)) {}
void FGAPIENTRY glutButtonBoxFunc(void (*)(int, int)) {}
void FGAPIENTRY glutDialsFunc(void (*)(int, int)) {}
void FGAPIENTRY glutTabletMotionFunc(void (*)(int, int)) {}
void FGAPIENTRY glutTabletButtonFunc(void (*)(int, int, int, int)) {}
void FGAPIENTRY glutTimerFunc(unsigned int ms, void (*f)(int), int value) {
  auto& r = rec();
  if (f) r.timers.push_back({r.clock_ms + ms, r.timer_order++, f, value});
}

int FGAPIENTRY glutCreateMenu(void (*f)(int)) {
  auto& r = rec();
  r.menus.push_back(f);
  r.current_menu = static_cast<int>(r.menus.size());
  return r.current_menu;
}
void FGAPIENTRY glutDestroyMenu(int) {}
int FGAPIENTRY glutGetMenu(void) { return rec().current_menu; }
void FGAPIENTRY glutSetMenu(int menu) { rec().current_menu = menu; }
void FGAPIENTRY glutAddMenuEntry(const char*, int) {}
void FGAPIENTRY glutAddSubMenu(const char*, int) {}
void FGAPIENTRY glutChangeToMenuEntry(int, const char*, int) {}
void FGAPIENTRY glutChangeToSubMenu(int, const char*, int) {}
void FGAPIENTRY glutRemoveMenuItem(int) {}
void FGAPIENTRY glutAttachMenu(int) {}
void FGAPIENTRY glutDetachMenu(int) {}

void FGAPIENTRY glutMainLoop(void) { fl::record::main_loop(); }
void FGAPIENTRY glutMainLoopEvent(void) {
  auto& r = rec();
  if (r.redisplay) fl::record::call_display();
}
void FGAPIENTRY glutLeaveMainLoop(void) { fl::record::finish_and_exit(0); }
void FGAPIENTRY glutExit(void) { fl::record::finish_and_exit(0); }

int FGAPIENTRY glutGet(GLenum what) {
  auto& r = rec();
  const unsigned m = r.display_mode;
  switch (what) {
    case GLUT_WINDOW_X: case GLUT_WINDOW_Y: return 0;
    case GLUT_WINDOW_WIDTH: case GLUT_INIT_WINDOW_WIDTH: return r.width;
    case GLUT_WINDOW_HEIGHT: case GLUT_INIT_WINDOW_HEIGHT: return r.height;
    case GLUT_SCREEN_WIDTH: return 1280;
    case GLUT_SCREEN_HEIGHT: return 1024;
    case GLUT_WINDOW_BUFFER_SIZE: return 32;
    case GLUT_WINDOW_RED_SIZE: case GLUT_WINDOW_GREEN_SIZE: case GLUT_WINDOW_BLUE_SIZE:
    case GLUT_WINDOW_ALPHA_SIZE: return 8;
    case GLUT_WINDOW_DEPTH_SIZE: return (m & GLUT_DEPTH) ? 24 : 0;
    case GLUT_WINDOW_STENCIL_SIZE: return (m & GLUT_STENCIL) ? 8 : 0;
    case GLUT_WINDOW_DOUBLEBUFFER: return (m & GLUT_DOUBLE) ? 1 : 0;
    case GLUT_WINDOW_RGBA: return 1;
    case GLUT_WINDOW_COLORMAP_SIZE: return 0;
    case GLUT_WINDOW_NUM_SAMPLES: return 0;
    case GLUT_WINDOW_STEREO: return 0;
    case GLUT_WINDOW_PARENT: case GLUT_WINDOW_NUM_CHILDREN: return 0;
    case GLUT_INIT_DISPLAY_MODE: return static_cast<int>(m);
    case GLUT_DISPLAY_MODE_POSSIBLE: return 1;
    case GLUT_ELAPSED_TIME: return static_cast<int>(r.clock_ms);
    case kGlutInitState: return 1;
    case kGlutVersion: return 30400;  // freeglut 3.4
    default: return 0;
  }
}
int FGAPIENTRY glutDeviceGet(GLenum what) {
  switch (what) {
    case GLUT_HAS_KEYBOARD: case GLUT_HAS_MOUSE: return 1;
    case GLUT_NUM_MOUSE_BUTTONS: return 3;
    default: return 0;
  }
}
int FGAPIENTRY glutGetModifiers(void) { return rec().modifiers; }
int FGAPIENTRY glutLayerGet(GLenum) { return 0; }
int FGAPIENTRY glutExtensionSupported(const char*) { return 0; }

void FGAPIENTRY glutSolidSphere(double r, GLint s, GLint t) { fl::record::shape(Fn::glutSolidSphere, {pa(r), pa(s), pa(t)}); }
void FGAPIENTRY glutWireSphere(double r, GLint s, GLint t) { fl::record::shape(Fn::glutWireSphere, {pa(r), pa(s), pa(t)}); }
void FGAPIENTRY glutSolidTorus(double a, double b, GLint s, GLint t) {
  fl::record::shape(Fn::glutSolidTorus, {pa(a), pa(b), pa(s), pa(t)});
}
void FGAPIENTRY glutWireTorus(double a, double b, GLint s, GLint t) {
  fl::record::shape(Fn::glutWireTorus, {pa(a), pa(b), pa(s), pa(t)});
}
void FGAPIENTRY glutSolidCube(double s) { fl::record::shape(Fn::glutSolidCube, {pa(s)}); }
void FGAPIENTRY glutWireCube(double s) { fl::record::shape(Fn::glutWireCube, {pa(s)}); }
void FGAPIENTRY glutSolidTetrahedron(void) { fl::record::shape(Fn::glutSolidTetrahedron, {}); }
void FGAPIENTRY glutWireTetrahedron(void) { fl::record::shape(Fn::glutWireTetrahedron, {}); }
void FGAPIENTRY glutSolidOctahedron(void) { fl::record::shape(Fn::glutSolidOctahedron, {}); }
void FGAPIENTRY glutWireOctahedron(void) { fl::record::shape(Fn::glutWireOctahedron, {}); }
void FGAPIENTRY glutSolidDodecahedron(void) { fl::record::shape(Fn::glutSolidDodecahedron, {}); }
void FGAPIENTRY glutWireDodecahedron(void) { fl::record::shape(Fn::glutWireDodecahedron, {}); }
void FGAPIENTRY glutSolidIcosahedron(void) { fl::record::shape(Fn::glutSolidIcosahedron, {}); }
void FGAPIENTRY glutWireIcosahedron(void) { fl::record::shape(Fn::glutWireIcosahedron, {}); }
void FGAPIENTRY glutSolidCone(double a, double b, GLint s, GLint t) {
  fl::record::shape(Fn::glutSolidCone, {pa(a), pa(b), pa(s), pa(t)});
}
void FGAPIENTRY glutWireCone(double a, double b, GLint s, GLint t) {
  fl::record::shape(Fn::glutWireCone, {pa(a), pa(b), pa(s), pa(t)});
}
void FGAPIENTRY glutSolidTeapot(double s) { fl::record::shape(Fn::glutSolidTeapot, {pa(s)}); }
void FGAPIENTRY glutWireTeapot(double s) { fl::record::shape(Fn::glutWireTeapot, {pa(s)}); }

}  // extern "C"

#pragma GCC visibility pop
