// The GLUT of the compiled scenes, the frame-end interposers and the in-process OSMesa run.
//
// The generated C files call GLUT as declared by <GL/glut.h>; this executable does not link
// libglut (which needs an X display) but defines those functions itself, with C linkage:
//  * glutInitWindowSize / glutInitDisplayMode record what the body asks for (freeglut's rules);
//  * glutSwapBuffers does what freeglut 3.4 does on its single-buffered window, glFlush(), and
//    ends a frame;
//  * the ten shapes issue exactly the GL calls freeglut 3.4 issues on its GL 1.1 client-array
//    path, with the arrays fl::scenes' generator produces (glut_shapes.h documents the sequence;
//    scenes/tests/freeglut_fidelity checks it against the real libglut);
//  * gluPerspective, gluLookAt and gluOrtho2D make the GL calls GLU 9.0.2 makes, with the
//    matrices the scene language computes for them (scenes/src/glu_matrices.h, held to libGLU's
//    bits by a test), so that a scene's GLU calls need no libGLU and its libGL.
//
// glFlush and glFinish are GL functions, and the body calls them directly. This executable
// defines them too: the static linker binds the generated C code's calls to these definitions,
// which forward to OSMesa's (found with dlsym(RTLD_NEXT, ...)) and then capture a frame. Nothing
// else in this executable may call glFlush/glFinish by name: the shim uses the real pointers.
#include <GL/gl.h>
#include <GL/glut.h>
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "compiled_scene.h"
#include "fixedlight/scenes/glut_shapes.h"
#include "glu_matrices.h"

namespace fl::compiled_c {
namespace {

using GlVoidFn = void(GLAPIENTRY*)(void);

GlVoidFn real_gl(const char* name) {
  void* p = dlsym(RTLD_NEXT, name);
  if (!p) {
    std::fprintf(stderr, "compiled_c: dlsym(RTLD_NEXT, \"%s\") found nothing: %s\n", name, dlerror());
    std::abort();
  }
  GlVoidFn f;
  std::memcpy(&f, &p, sizeof f);
  return f;
}

GlVoidFn real_glFlush() {
  static const GlVoidFn f = real_gl("glFlush");
  return f;
}

GlVoidFn real_glFinish() {
  static const GlVoidFn f = real_gl("glFinish");
  return f;
}

enum class Phase { Idle, Probe, Render };

// The state of the one run in progress (a compiled program is one process: GLUT state starts
// fresh for each run, and the probe run's GLUT state is thrown away).
struct RunState {
  Phase phase = Phase::Idle;
  // glutInitWindowSize / glutInitDisplayMode, as freeglut keeps them (fgState.Size, DisplayMode).
  int size_x = 300, size_y = 300;
  bool size_use = false;
  bool size_called = false, mode_called = false;
  unsigned display_mode = GLUT_RGBA | GLUT_SINGLE;
  // freeglut computes the teapot normals once per process, at the first call's size.
  double first_solid_teapot = NAN, first_wire_teapot = NAN;
  // freeglut's arrays: kept until the run ends (freeglut frees or reuses them; a later draw that
  // still read them would be a scene error the parser rejects).
  std::vector<std::unique_ptr<scenes::ShapeMesh>> meshes;
  std::vector<std::unique_ptr<std::vector<unsigned char>>> index_buffers;
  // The render context.
  OSMesaContext ctx = nullptr;
  std::vector<GLubyte> buffer;
  int width = 0, height = 0;
  bool depth = false;
  CompiledRun* out = nullptr;
  int nesting = 0;  // frame ends reached from inside a frame end (never expected)
};

RunState g;

conformance::Frame capture() {
  conformance::Frame fr;
  fr.width = g.width;
  fr.height = g.height;
  fr.rgba.assign(g.buffer.begin(), g.buffer.end());
  if (g.depth) {
    GLint w = 0, h = 0, bytes = 0;
    void* db = nullptr;
    if (!OSMesaGetDepthBuffer(g.ctx, &w, &h, &bytes, &db) || !db || bytes != 4 || w != g.width ||
        h != g.height) {
      if (g.out && g.out->ok) {
        g.out->ok = false;
        g.out->message = "OSMesaGetDepthBuffer gave no 32-bit depth buffer of the window size (got " +
                         std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(bytes) +
                         " bytes per value)";
      }
    } else {
      const auto* d32 = static_cast<const uint32_t*>(db);
      fr.depth.assign(d32, d32 + static_cast<std::size_t>(w) * h);
      for (auto& v : fr.depth) v &= 0xFFFFFFu;  // 24 bits in the low bits of each word
    }
  }
  return fr;
}

// A frame end the body reached: the framebuffer after glFinish.
void end_frame(const char* by) {
  if (g.phase != Phase::Render || !g.out) return;
  if (g.nesting++ == 0) {
    real_glFinish()();
    g.out->frame_ends.push_back({by, capture()});
  } else if (g.out->ok) {
    g.out->ok = false;
    g.out->message = std::string("a frame end (") + by + ") was reached from inside another one";
  }
  --g.nesting;
}

// freeglut 3.4's GL 1.1 client-array path (fghDrawGeometrySolid11 / fghDrawGeometryWire11 and
// the teapot's variant with texture coordinates), for one ShapeMesh.
void draw_freeglut_11(scenes::ShapeMesh mesh_value) {
  if (mesh_value.draws.empty()) return;  // degenerate arguments: freeglut makes no GL call
  g.meshes.push_back(std::make_unique<scenes::ShapeMesh>(std::move(mesh_value)));
  const scenes::ShapeMesh& mesh = *g.meshes.back();
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, mesh.positions.data());
  glNormalPointer(GL_FLOAT, 0, mesh.normals.data());
  if (!mesh.texcoords.empty()) {
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glTexCoordPointer(2, GL_FLOAT, 0, mesh.texcoords.data());
  }
  for (const scenes::ShapeDraw& d : mesh.draws) {
    if (d.indices.empty()) {
      glDrawArrays(d.mode, static_cast<GLint>(d.first), static_cast<GLsizei>(d.count));
      continue;
    }
    // The index list narrowed to the type freeglut passes (always GL_UNSIGNED_SHORT in 3.4).
    auto bytes = std::make_unique<std::vector<unsigned char>>();
    const std::size_t n = d.indices.size();
    switch (d.index_type) {
      case GL_UNSIGNED_BYTE:
        bytes->resize(n);
        for (std::size_t i = 0; i < n; ++i) (*bytes)[i] = static_cast<GLubyte>(d.indices[i]);
        break;
      case GL_UNSIGNED_SHORT:
        bytes->resize(n * sizeof(GLushort));
        for (std::size_t i = 0; i < n; ++i) {
          const auto v = static_cast<GLushort>(d.indices[i]);
          std::memcpy(bytes->data() + i * sizeof v, &v, sizeof v);
        }
        break;
      default:
        bytes->resize(n * sizeof(GLuint));
        for (std::size_t i = 0; i < n; ++i) {
          const auto v = static_cast<GLuint>(d.indices[i]);
          std::memcpy(bytes->data() + i * sizeof v, &v, sizeof v);
        }
        break;
    }
    glDrawElements(d.mode, static_cast<GLsizei>(n), d.index_type, bytes->data());
    g.index_buffers.push_back(std::move(bytes));
  }
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  if (!mesh.texcoords.empty()) glDisableClientState(GL_TEXTURE_COORD_ARRAY);
}

scenes::ShapeMesh teapot(double size, double* first, bool solid) {
  // The first call of a process computes the normals from its own size; later calls reuse them.
  if (std::isnan(*first)) {
    *first = size;
    return solid ? scenes::glut_solid_teapot(size) : scenes::glut_wire_teapot(size);
  }
  return solid ? scenes::glut_solid_teapot(size, *first) : scenes::glut_wire_teapot(size, *first);
}

struct ScopedContext {
  OSMesaContext ctx = nullptr;
  ~ScopedContext() {
    if (ctx) OSMesaDestroyContext(ctx);
  }
};

void reset_glut_state() { g = RunState{}; }

}  // namespace

CompiledRun run_compiled_scene(SceneBody body) {
  CompiledRun run;
  run.ok = true;

  // 1. The throwaway run: a 1x1 context, no captures; it learns the GLUT init calls.
  reset_glut_state();
  {
    std::vector<GLubyte> pixel(4, 0);
    ScopedContext probe;
    probe.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (!probe.ctx || !OSMesaMakeCurrent(probe.ctx, pixel.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      run.ok = false;
      run.message = "the throwaway 1x1 OSMesa context could not be created";
      return run;
    }
    g.phase = Phase::Probe;
    body();
    g.phase = Phase::Idle;
    real_glFinish()();
  }
  run.window_size_called = g.size_called;
  run.display_mode_called = g.mode_called;
  run.display_mode = g.display_mode;
  // freeglut opens its window at fgState.Size when Use is set, else at its default 300x300.
  run.width = g.size_use ? g.size_x : 300;
  run.height = g.size_use ? g.size_y : 300;
  const bool depth = (g.display_mode & GLUT_DEPTH) != 0;

  // 2. The real run: the context exactly as the reference creates it, GLUT state fresh.
  reset_glut_state();
  ScopedContext real;
  real.ctx = OSMesaCreateContextExt(OSMESA_RGBA, depth ? 24 : 0, 0, 0, nullptr);
  g.buffer.assign(static_cast<std::size_t>(run.width) * run.height * 4, 0);
  if (!real.ctx || !OSMesaMakeCurrent(real.ctx, g.buffer.data(), GL_UNSIGNED_BYTE, run.width, run.height)) {
    run.ok = false;
    run.message = "the OSMesa context could not be created";
    return run;
  }
  if (const GLubyte* r = glGetString(GL_RENDERER)) run.renderer = reinterpret_cast<const char*>(r);
  g.ctx = real.ctx;
  g.width = run.width;
  g.height = run.height;
  g.depth = depth;
  g.out = &run;
  g.phase = Phase::Render;
  body();
  g.phase = Phase::Idle;
  real_glFinish()();
  run.end_of_body = capture();
  g.out = nullptr;
  g.ctx = nullptr;
  OSMesaDestroyContext(real.ctx);  // before its buffer goes
  real.ctx = nullptr;
  reset_glut_state();
  return run;
}

}  // namespace fl::compiled_c

using fl::compiled_c::g;
using fl::compiled_c::Phase;

// ---- GL frame ends, interposed ----

extern "C" {

void GLAPIENTRY glFlush(void) {
  fl::compiled_c::real_glFlush()();
  fl::compiled_c::end_frame("glFlush");
}

void GLAPIENTRY glFinish(void) {
  fl::compiled_c::real_glFinish()();
  fl::compiled_c::end_frame("glFinish");
}

// ---- GLU's viewing calls ----

void GLAPIENTRY gluPerspective(GLdouble fovy, GLdouble aspect, GLdouble zNear, GLdouble zFar) {
  if (const auto m = fl::scenes::detail::glu_perspective_matrix(fovy, aspect, zNear, zFar)) glMultMatrixd(m->data());
}

void GLAPIENTRY gluLookAt(GLdouble eyeX, GLdouble eyeY, GLdouble eyeZ, GLdouble centerX, GLdouble centerY,
                          GLdouble centerZ, GLdouble upX, GLdouble upY, GLdouble upZ) {
  const auto m = fl::scenes::detail::glu_look_at_matrix(eyeX, eyeY, eyeZ, centerX, centerY, centerZ, upX, upY, upZ);
  glMultMatrixf(m.data());
  glTranslated(-eyeX, -eyeY, -eyeZ);
}

void GLAPIENTRY gluOrtho2D(GLdouble left, GLdouble right, GLdouble bottom, GLdouble top) {
  glOrtho(left, right, bottom, top, -1.0, 1.0);
}

// ---- GLUT ----

void FGAPIENTRY glutInitWindowSize(int width, int height) {
  if (g.phase != Phase::Probe) return;  // the window exists by now; the probe has learned it
  g.size_called = true;
  g.size_x = width;
  g.size_y = height;
  g.size_use = width > 0 && height > 0;  // freeglut: fgState.Size.Use
}

void FGAPIENTRY glutInitDisplayMode(unsigned int displayMode) {
  if (g.phase != Phase::Probe) return;
  g.mode_called = true;
  g.display_mode = displayMode;
}

void FGAPIENTRY glutSwapBuffers(void) {
  // freeglut 3.4: glFlush(), then glXSwapBuffers only for a double-buffered window; the
  // reference's window is its single OSMesa buffer.
  fl::compiled_c::real_glFlush()();
  fl::compiled_c::end_frame("glutSwapBuffers");
}

void FGAPIENTRY glutSolidSphere(double radius, GLint slices, GLint stacks) {
  fl::compiled_c::draw_freeglut_11(fl::scenes::glut_solid_sphere(radius, slices, stacks));
}

void FGAPIENTRY glutWireSphere(double radius, GLint slices, GLint stacks) {
  fl::compiled_c::draw_freeglut_11(fl::scenes::glut_wire_sphere(radius, slices, stacks));
}

void FGAPIENTRY glutSolidTorus(double innerRadius, double outerRadius, GLint sides, GLint rings) {
  fl::compiled_c::draw_freeglut_11(fl::scenes::glut_solid_torus(innerRadius, outerRadius, sides, rings));
}

void FGAPIENTRY glutWireTorus(double innerRadius, double outerRadius, GLint sides, GLint rings) {
  fl::compiled_c::draw_freeglut_11(fl::scenes::glut_wire_torus(innerRadius, outerRadius, sides, rings));
}

void FGAPIENTRY glutSolidCube(double size) {
  fl::compiled_c::draw_freeglut_11(fl::scenes::glut_solid_cube(size));
}

void FGAPIENTRY glutWireCube(double size) {
  fl::compiled_c::draw_freeglut_11(fl::scenes::glut_wire_cube(size));
}

void FGAPIENTRY glutSolidTetrahedron(void) { fl::compiled_c::draw_freeglut_11(fl::scenes::glut_solid_tetrahedron()); }

void FGAPIENTRY glutWireTetrahedron(void) { fl::compiled_c::draw_freeglut_11(fl::scenes::glut_wire_tetrahedron()); }

void FGAPIENTRY glutSolidOctahedron(void) { fl::compiled_c::draw_freeglut_11(fl::scenes::glut_solid_octahedron()); }

void FGAPIENTRY glutWireOctahedron(void) { fl::compiled_c::draw_freeglut_11(fl::scenes::glut_wire_octahedron()); }

void FGAPIENTRY glutSolidDodecahedron(void) { fl::compiled_c::draw_freeglut_11(fl::scenes::glut_solid_dodecahedron()); }

void FGAPIENTRY glutWireDodecahedron(void) { fl::compiled_c::draw_freeglut_11(fl::scenes::glut_wire_dodecahedron()); }

void FGAPIENTRY glutSolidIcosahedron(void) { fl::compiled_c::draw_freeglut_11(fl::scenes::glut_solid_icosahedron()); }

void FGAPIENTRY glutWireIcosahedron(void) { fl::compiled_c::draw_freeglut_11(fl::scenes::glut_wire_icosahedron()); }

void FGAPIENTRY glutSolidCone(double base, double height, GLint slices, GLint stacks) {
  fl::compiled_c::draw_freeglut_11(fl::scenes::glut_solid_cone(base, height, slices, stacks));
}

void FGAPIENTRY glutWireCone(double base, double height, GLint slices, GLint stacks) {
  fl::compiled_c::draw_freeglut_11(fl::scenes::glut_wire_cone(base, height, slices, stacks));
}

void FGAPIENTRY glutSolidTeapot(double size) {
  fl::compiled_c::draw_freeglut_11(fl::compiled_c::teapot(size, &g.first_solid_teapot, true));
}

void FGAPIENTRY glutWireTeapot(double size) {
  fl::compiled_c::draw_freeglut_11(fl::compiled_c::teapot(size, &g.first_wire_teapot, false));
}

}  // extern "C"
