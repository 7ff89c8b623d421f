// The reference child: replays a scene in OSMesa (render pass for frames and errors, feedback
// pass for per-vertex values) and writes the results to stdout.
#include <GL/osmesa.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "fixedlight/conformance/reference.h"
#include "fixedlight/raster/machine.h"
#include "fixedlight/conformance/replay.h"
#include "fixedlight/scenes/parser.h"
#include "wire.h"

namespace fl::conformance {
namespace {

using scenes::Arg;
using scenes::ArrayDecl;
using scenes::Call;
using scenes::Fn;

using ClampColorFn = void (*)(GLenum, GLenum);

// Scene calls into the current OSMesa context, each to the entry point the scene names.
class OsmesaBackend : public Backend {
 public:
  explicit OsmesaBackend(std::vector<Frame>* frames, int width, int height, const GLubyte* buffer,
                         OSMesaContext ctx, bool depth)
      : frames_(frames), width_(width), height_(height), buffer_(buffer), ctx_(ctx), depth_(depth) {}

  void call(const Call& c, const std::vector<ArrayDecl>& arrays) override {
    const auto n = [&](int i) { return static_cast<GLint>(c.args[i].integer); };
    const auto u = [&](int i) { return static_cast<GLenum>(c.args[i].integer); };
    const auto f = [&](int i) { return static_cast<GLfloat>(c.args[i].real); };
    const auto d = [&](int i) { return static_cast<GLdouble>(c.args[i].real); };
    const auto ub = [&](int i) { return static_cast<GLubyte>(c.args[i].integer); };
    const auto p = [&](int i) { return c.args[i].pointer(arrays); };
    const auto pf = [&](int i) { return static_cast<const GLfloat*>(p(i)); };
    const auto pd = [&](int i) { return static_cast<const GLdouble*>(p(i)); };
    const auto pi = [&](int i) { return static_cast<const GLint*>(p(i)); };
    const auto pub = [&](int i) { return static_cast<const GLubyte*>(p(i)); };
    switch (c.fn) {
      case Fn::Materialf: glMaterialf(u(0), u(1), f(2)); break;
      case Fn::Materiali: glMateriali(u(0), u(1), n(2)); break;
      case Fn::Materialfv: glMaterialfv(u(0), u(1), pf(2)); break;
      case Fn::Materialiv: glMaterialiv(u(0), u(1), pi(2)); break;
      case Fn::Lightf: glLightf(u(0), u(1), f(2)); break;
      case Fn::Lighti: glLighti(u(0), u(1), n(2)); break;
      case Fn::Lightfv: glLightfv(u(0), u(1), pf(2)); break;
      case Fn::Lightiv: glLightiv(u(0), u(1), pi(2)); break;
      case Fn::LightModelf: glLightModelf(u(0), f(1)); break;
      case Fn::LightModeli: glLightModeli(u(0), n(1)); break;
      case Fn::LightModelfv: glLightModelfv(u(0), pf(1)); break;
      case Fn::LightModeliv: glLightModeliv(u(0), pi(1)); break;
      case Fn::ColorMaterial: glColorMaterial(u(0), u(1)); break;
      case Fn::Enable: glEnable(u(0)); break;
      case Fn::Disable: glDisable(u(0)); break;
      case Fn::ShadeModel: glShadeModel(u(0)); break;
      case Fn::FrontFace: glFrontFace(u(0)); break;
      case Fn::CullFace: glCullFace(u(0)); break;
      case Fn::PolygonMode: glPolygonMode(u(0), u(1)); break;
      case Fn::DepthFunc: glDepthFunc(u(0)); break;
      case Fn::DepthMask: glDepthMask(static_cast<GLboolean>(c.args[0].integer)); break;
      case Fn::Clear: glClear(static_cast<GLbitfield>(c.args[0].integer)); break;
      case Fn::ClearColor: glClearColor(f(0), f(1), f(2), f(3)); break;
      case Fn::ClearDepth: glClearDepth(d(0)); break;
      case Fn::Viewport: glViewport(n(0), n(1), n(2), n(3)); break;
      case Fn::DepthRange: glDepthRange(d(0), d(1)); break;
      case Fn::PointSize: glPointSize(f(0)); break;
      case Fn::LineWidth: glLineWidth(f(0)); break;
      case Fn::MatrixMode: glMatrixMode(u(0)); break;
      case Fn::LoadIdentity: glLoadIdentity(); break;
      case Fn::LoadMatrixf: glLoadMatrixf(pf(0)); break;
      case Fn::LoadMatrixd: glLoadMatrixd(pd(0)); break;
      case Fn::MultMatrixf: glMultMatrixf(pf(0)); break;
      case Fn::MultMatrixd: glMultMatrixd(pd(0)); break;
      case Fn::PushMatrix: glPushMatrix(); break;
      case Fn::PopMatrix: glPopMatrix(); break;
      case Fn::Rotatef: glRotatef(f(0), f(1), f(2), f(3)); break;
      case Fn::Rotated: glRotated(d(0), d(1), d(2), d(3)); break;
      case Fn::Translatef: glTranslatef(f(0), f(1), f(2)); break;
      case Fn::Translated: glTranslated(d(0), d(1), d(2)); break;
      case Fn::Scalef: glScalef(f(0), f(1), f(2)); break;
      case Fn::Scaled: glScaled(d(0), d(1), d(2)); break;
      case Fn::Frustum: glFrustum(d(0), d(1), d(2), d(3), d(4), d(5)); break;
      case Fn::Ortho: glOrtho(d(0), d(1), d(2), d(3), d(4), d(5)); break;
      case Fn::Begin: glBegin(u(0)); break;
      case Fn::End: glEnd(); break;
      case Fn::Vertex2f: glVertex2f(f(0), f(1)); break;
      case Fn::Vertex2d: glVertex2d(d(0), d(1)); break;
      case Fn::Vertex3f: glVertex3f(f(0), f(1), f(2)); break;
      case Fn::Vertex3d: glVertex3d(d(0), d(1), d(2)); break;
      case Fn::Vertex4f: glVertex4f(f(0), f(1), f(2), f(3)); break;
      case Fn::Vertex4d: glVertex4d(d(0), d(1), d(2), d(3)); break;
      case Fn::Vertex2fv: glVertex2fv(pf(0)); break;
      case Fn::Vertex2dv: glVertex2dv(pd(0)); break;
      case Fn::Vertex3fv: glVertex3fv(pf(0)); break;
      case Fn::Vertex3dv: glVertex3dv(pd(0)); break;
      case Fn::Vertex4fv: glVertex4fv(pf(0)); break;
      case Fn::Vertex4dv: glVertex4dv(pd(0)); break;
      case Fn::Rectf: glRectf(f(0), f(1), f(2), f(3)); break;
      case Fn::Rectd: glRectd(d(0), d(1), d(2), d(3)); break;
      case Fn::Recti: glRecti(n(0), n(1), n(2), n(3)); break;
      case Fn::Normal3f: glNormal3f(f(0), f(1), f(2)); break;
      case Fn::Normal3d: glNormal3d(d(0), d(1), d(2)); break;
      case Fn::Normal3fv: glNormal3fv(pf(0)); break;
      case Fn::Normal3dv: glNormal3dv(pd(0)); break;
      case Fn::Color3f: glColor3f(f(0), f(1), f(2)); break;
      case Fn::Color3d: glColor3d(d(0), d(1), d(2)); break;
      case Fn::Color3ub: glColor3ub(ub(0), ub(1), ub(2)); break;
      case Fn::Color4f: glColor4f(f(0), f(1), f(2), f(3)); break;
      case Fn::Color4d: glColor4d(d(0), d(1), d(2), d(3)); break;
      case Fn::Color4ub: glColor4ub(ub(0), ub(1), ub(2), ub(3)); break;
      case Fn::Color3fv: glColor3fv(pf(0)); break;
      case Fn::Color3dv: glColor3dv(pd(0)); break;
      case Fn::Color3ubv: glColor3ubv(pub(0)); break;
      case Fn::Color4fv: glColor4fv(pf(0)); break;
      case Fn::Color4dv: glColor4dv(pd(0)); break;
      case Fn::Color4ubv: glColor4ubv(pub(0)); break;
      case Fn::VertexPointer: glVertexPointer(n(0), u(1), n(2), p(3)); break;
      case Fn::NormalPointer: glNormalPointer(u(0), n(1), p(2)); break;
      case Fn::ColorPointer: glColorPointer(n(0), u(1), n(2), p(3)); break;
      case Fn::EnableClientState: glEnableClientState(u(0)); break;
      case Fn::DisableClientState: glDisableClientState(u(0)); break;
      case Fn::DrawArrays: glDrawArrays(u(0), n(1), n(2)); break;
      case Fn::DrawElements: glDrawElements(u(0), n(1), u(2), p(3)); break;
      case Fn::ArrayElement: glArrayElement(n(0)); break;
      case Fn::Flush: glFlush(); break;
      case Fn::Finish: glFinish(); break;
      case Fn::glutSwapBuffers: glFlush(); break;  // GLUT's swap implies a flush
      // Accepted, not modelled: replayed so that the reference draws what the program drew.
      case Fn::Hint: glHint(u(0), u(1)); break;
      case Fn::DrawBuffer: glDrawBuffer(u(0)); break;
      case Fn::ReadBuffer: glReadBuffer(u(0)); break;
      case Fn::PixelStorei: glPixelStorei(u(0), n(1)); break;
      case Fn::PixelStoref: glPixelStoref(u(0), f(1)); break;
      case Fn::ClearIndex: glClearIndex(f(0)); break;
      case Fn::TexCoord1f: glTexCoord1f(f(0)); break;
      case Fn::TexCoord2f: glTexCoord2f(f(0), f(1)); break;
      case Fn::TexCoord3f: glTexCoord3f(f(0), f(1), f(2)); break;
      case Fn::TexCoord4f: glTexCoord4f(f(0), f(1), f(2), f(3)); break;
      case Fn::TexCoord1d: glTexCoord1d(d(0)); break;
      case Fn::TexCoord2d: glTexCoord2d(d(0), d(1)); break;
      case Fn::TexCoord3d: glTexCoord3d(d(0), d(1), d(2)); break;
      case Fn::TexCoord4d: glTexCoord4d(d(0), d(1), d(2), d(3)); break;
      case Fn::TexCoord1fv: glTexCoord1fv(pf(0)); break;
      case Fn::TexCoord2fv: glTexCoord2fv(pf(0)); break;
      case Fn::TexCoord3fv: glTexCoord3fv(pf(0)); break;
      case Fn::TexCoord4fv: glTexCoord4fv(pf(0)); break;
      case Fn::TexCoord1dv: glTexCoord1dv(pd(0)); break;
      case Fn::TexCoord2dv: glTexCoord2dv(pd(0)); break;
      case Fn::TexCoord3dv: glTexCoord3dv(pd(0)); break;
      case Fn::TexCoord4dv: glTexCoord4dv(pd(0)); break;
      case Fn::TexCoordPointer: glTexCoordPointer(n(0), u(1), n(2), p(3)); break;
      case Fn::BlendFunc: glBlendFunc(u(0), u(1)); break;
      case Fn::AlphaFunc: glAlphaFunc(u(0), f(1)); break;
      case Fn::Fogf: glFogf(u(0), f(1)); break;
      case Fn::Fogi: glFogi(u(0), n(1)); break;
      case Fn::Fogfv: glFogfv(u(0), pf(1)); break;
      case Fn::Fogiv: glFogiv(u(0), pi(1)); break;
      case Fn::LineStipple: glLineStipple(n(0), static_cast<GLushort>(c.args[1].integer)); break;
      case Fn::PolygonStipple: glPolygonStipple(pub(0)); break;
      case Fn::PolygonOffset: glPolygonOffset(f(0), f(1)); break;
      case Fn::ColorMask:
        glColorMask(static_cast<GLboolean>(n(0)), static_cast<GLboolean>(n(1)), static_cast<GLboolean>(n(2)),
                    static_cast<GLboolean>(n(3)));
        break;
      case Fn::StencilFunc: glStencilFunc(u(0), n(1), u(2)); break;
      case Fn::StencilOp: glStencilOp(u(0), u(1), u(2)); break;
      case Fn::StencilMask: glStencilMask(u(0)); break;
      case Fn::ClearStencil: glClearStencil(n(0)); break;
      case Fn::Scissor: glScissor(n(0), n(1), n(2), n(3)); break;
      case Fn::LogicOp: glLogicOp(u(0)); break;
      case Fn::ClipPlane: glClipPlane(u(0), pd(1)); break;
      case Fn::TexEnvf: glTexEnvf(u(0), u(1), f(2)); break;
      case Fn::TexEnvi: glTexEnvi(u(0), u(1), n(2)); break;
      case Fn::TexEnvfv: glTexEnvfv(u(0), u(1), pf(2)); break;
      case Fn::TexEnviv: glTexEnviv(u(0), u(1), pi(2)); break;
      case Fn::TexParameterf: glTexParameterf(u(0), u(1), f(2)); break;
      case Fn::TexParameteri: glTexParameteri(u(0), u(1), n(2)); break;
      case Fn::TexParameterfv: glTexParameterfv(u(0), u(1), pf(2)); break;
      case Fn::TexParameteriv: glTexParameteriv(u(0), u(1), pi(2)); break;
      case Fn::TexGeni: glTexGeni(u(0), u(1), n(2)); break;
      case Fn::TexGenf: glTexGenf(u(0), u(1), f(2)); break;
      case Fn::TexGend: glTexGend(u(0), u(1), d(2)); break;
      case Fn::TexGeniv: glTexGeniv(u(0), u(1), pi(2)); break;
      case Fn::TexGenfv: glTexGenfv(u(0), u(1), pf(2)); break;
      case Fn::TexGendv: glTexGendv(u(0), u(1), pd(2)); break;
      case Fn::BindTexture: glBindTexture(u(0), u(1)); break;
      case Fn::DeleteTextures: glDeleteTextures(n(0), static_cast<const GLuint*>(p(1))); break;
      case Fn::TexImage1D: glTexImage1D(u(0), n(1), n(2), n(3), n(4), u(5), u(6), p(7)); break;
      case Fn::TexImage2D: glTexImage2D(u(0), n(1), n(2), n(3), n(4), n(5), u(6), u(7), p(8)); break;
      default: break;
    }
  }

  GLError take_error(bool inside_begin_end) override {
    if (inside_begin_end) return GLError::NoError;  // glGetError would itself be an error
    return static_cast<GLError>(glGetError());
  }

  void pass_through(uint32_t marker) override { glPassThrough(static_cast<GLfloat>(marker)); }

  void texcoord_array(const float* data, bool enable) override {
    if (enable) {
      glEnableClientState(GL_TEXTURE_COORD_ARRAY);
      glTexCoordPointer(2, GL_FLOAT, 0, data);
    } else {
      glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
  }

  // Benchmarks: the wall time of every frame, from the previous frame's end to its glFinish.
  void time_frames(std::vector<double>* seconds) {
    frame_seconds_ = seconds;
    frame_start_ = std::chrono::steady_clock::now();
  }

  void end_frame(int) override {
    if (frame_seconds_) {
      glFinish();
      frame_seconds_->push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - frame_start_).count());
    }
    if (!frames_) {
      frame_start_ = std::chrono::steady_clock::now();
      return;
    }
    glFinish();
    Frame fr;
    fr.width = width_;
    fr.height = height_;
    fr.rgba.assign(buffer_, buffer_ + static_cast<std::size_t>(width_) * height_ * 4);
    if (depth_) {
      GLint w = 0, h = 0, bytes = 0;
      void* db = nullptr;
      if (OSMesaGetDepthBuffer(ctx_, &w, &h, &bytes, &db) && db && bytes == 4) {
        const auto* d32 = static_cast<const uint32_t*>(db);
        fr.depth.assign(d32, d32 + static_cast<std::size_t>(w) * h);
        for (auto& v : fr.depth) v &= 0xFFFFFFu;  // 24 bits in the low bits of each word
      }
    }
    frames_->push_back(std::move(fr));
    frame_start_ = std::chrono::steady_clock::now();  // copying the frame is not the frame's time
  }

 private:
  std::vector<Frame>* frames_;
  std::vector<double>* frame_seconds_ = nullptr;
  std::chrono::steady_clock::time_point frame_start_{};
  int width_, height_;
  const GLubyte* buffer_;
  OSMesaContext ctx_;
  bool depth_;
};

// The colour-sum pass: each vertex the scene submits is drawn alone as a one-pixel point into
// its own pixel of a GL_FLOAT buffer, where the fragment stage stores primary + secondary colour
// unclamped. Lighting never depends on the projection or the viewport, so a per-vertex
// projection that puts the vertex on its pixel changes nothing of its colour. Points take the
// front colour, so this pass sees the front face's colour sum of every vertex.
class ColorSumBackend : public Backend {
 public:
  static constexpr int kSide = 512;  // the float buffer is kSide x kSide: one pixel per vertex

  ColorSumBackend(OsmesaBackend& inner, const GLfloat* buffer) : inner_(inner), buffer_(buffer) {}

  void call(const Call& c, const std::vector<ArrayDecl>& arrays) override {
    if (in_block_) {
      switch (c.fn) {
        case Fn::End:
          finish_draw();
          in_block_ = false;
          return;
        case Fn::Vertex2f: case Fn::Vertex2d: case Fn::Vertex3f: case Fn::Vertex3d: case Fn::Vertex4f:
        case Fn::Vertex4d: case Fn::Vertex2fv: case Fn::Vertex2dv: case Fn::Vertex3fv: case Fn::Vertex3dv:
        case Fn::Vertex4fv: case Fn::Vertex4dv:
          point([&] { inner_.call(c, arrays); });
          return;
        case Fn::ArrayElement:
          // Inside the block it updates the current normal and colour, then emits a vertex.
          if (vertex_array_enabled()) point([&] { inner_.call(c, arrays); });
          else inner_.call(c, arrays);
          return;
        case Fn::Normal3f: case Fn::Normal3d: case Fn::Normal3fv: case Fn::Normal3dv:
        case Fn::Color3f: case Fn::Color3d: case Fn::Color3ub: case Fn::Color4f: case Fn::Color4d:
        case Fn::Color4ub: case Fn::Color3fv: case Fn::Color3dv: case Fn::Color3ubv: case Fn::Color4fv:
        case Fn::Color4dv: case Fn::Color4ubv: case Fn::Materialf: case Fn::Materiali: case Fn::Materialfv:
        case Fn::Materialiv: case Fn::TexCoord1f: case Fn::TexCoord2f: case Fn::TexCoord3f: case Fn::TexCoord4f:
        case Fn::TexCoord1d: case Fn::TexCoord2d: case Fn::TexCoord3d: case Fn::TexCoord4d: case Fn::TexCoord1fv:
        case Fn::TexCoord2fv: case Fn::TexCoord3fv: case Fn::TexCoord4fv: case Fn::TexCoord1dv: case Fn::TexCoord2dv:
        case Fn::TexCoord3dv: case Fn::TexCoord4dv:
          inner_.call(c, arrays);  // current attributes: the same outside Begin/End
          return;
        default:
          return;  // not allowed inside Begin/End: a GL error that changes nothing
      }
    }
    switch (c.fn) {
      case Fn::Begin:
        if (c.args[0].integer >= 0 && c.args[0].integer <= GL_POLYGON) in_block_ = true;
        return;
      case Fn::Clear:
        return;  // the scene's clear would write its clear colour where no point lands (NaN)
      case Fn::DrawArrays:
      case Fn::DrawElements:
        array_draw(c, arrays);
        return;
      case Fn::Rectf: case Fn::Rectd: case Fn::Recti: {
        // The four corners, in the order _mesa_Rectf sends them.
        const auto v = [&](int i) {
          return c.fn == Fn::Recti ? static_cast<GLfloat>(c.args[i].integer) : static_cast<GLfloat>(c.args[i].real);
        };
        const GLfloat corners[4][2] = {{v(0), v(1)}, {v(2), v(1)}, {v(2), v(3)}, {v(0), v(3)}};
        for (const auto& xy : corners) point([&] { glVertex2f(xy[0], xy[1]); });
        finish_draw();
        return;
      }
      default:
        inner_.call(c, arrays);
    }
  }
  GLError take_error(bool) override {
    while (glGetError() != GL_NO_ERROR) {
    }
    return GLError::NoError;
  }
  void pass_through(uint32_t) override {}
  void texcoord_array(const float* data, bool enable) override { inner_.texcoord_array(data, enable); }
  void end_frame(int) override {}

  // Four floats per vertex the scene submitted, in submission order; NaN where no pixel was drawn.
  std::vector<float> sums;

 private:
  bool vertex_array_enabled() const {
    GLboolean on = GL_FALSE;
    glGetBooleanv(GL_VERTEX_ARRAY, &on);
    return on == GL_TRUE;
  }

  // Draws one vertex through `emit` into the next free pixel: inside glBegin(GL_POINTS)/glEnd,
  // or, for an array draw's vertex (`array`), as emit's own one-point array draw.
  template <class Emit>
  void point(Emit emit, bool array = false) {
    if (pending_ == std::size_t(kSide) * kSide) finish_draw();
    if (pending_ == 0) save_state();
    const int px = static_cast<int>(pending_ % kSide), py = static_cast<int>(pending_ / kSide);
    // clip = (tx * w_eye, ty * w_eye, 0, w_eye): the point lands on pixel (px, py) whatever its
    // eye position (w_eye is 1 for the usual affine modelview and w = 1 vertices). A projective
    // modelview (gluPerspective on the modelview stack) can give w_eye < 0, which clipping
    // removes: the point is drawn a second time through the negated matrix, clip = -(...), and
    // exactly one of the two survives (neither for w_eye = 0, whose pixel stays NaN).
    const GLfloat tx = (2.0f * (px + 0.5f)) / kSide - 1.0f, ty = (2.0f * (py + 0.5f)) / kSide - 1.0f;
    for (const GLfloat sign : {1.0f, -1.0f}) {
      const GLfloat proj[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, sign * tx, sign * ty, 0, sign};
      glMatrixMode(GL_PROJECTION);
      glLoadMatrixf(proj);
      glMatrixMode(GL_MODELVIEW);
      if (array) {
        emit();
        continue;
      }
      glBegin(GL_POINTS);
      emit();
      glEnd();
    }
    ++pending_;
  }

  void array_draw(const Call& c, const std::vector<ArrayDecl>& arrays) {
    // Without the vertex array too: Mesa draws such a draw's vertices (at the default position),
    // and the pass measures what the reference drew.
    const GLint count = static_cast<GLint>(c.args[c.fn == Fn::DrawArrays ? 2 : 1].integer);
    if (count < 0) return;
    // Each vertex as a one-point array draw of its index: the same vertex program inputs as the
    // scene's draw, and, like it, no change to the current colour and normal. (glArrayElement
    // would set them, and under GL_COLOR_MATERIAL the tracked material with them, which the
    // scene's own draw never does.)
    for (GLint k = 0; k < count; ++k) {
      GLint index;
      if (c.fn == Fn::DrawArrays) {
        index = static_cast<GLint>(c.args[1].integer) + k;
      } else {
        const void* p = c.args[3].pointer(arrays);
        const GLenum type = static_cast<GLenum>(c.args[2].integer);
        index = type == GL_UNSIGNED_BYTE    ? static_cast<const GLubyte*>(p)[k]
                : type == GL_UNSIGNED_SHORT ? static_cast<const GLushort*>(p)[k]
                                            : static_cast<GLint>(static_cast<const GLuint*>(p)[k]);
      }
      point([&] { glDrawArrays(GL_POINTS, index, 1); }, true);
    }
    finish_draw();
  }

  void save_state() {
    glGetIntegerv(GL_MATRIX_MODE, &matrix_mode_);
    glGetFloatv(GL_PROJECTION_MATRIX, projection_);
    glPushAttrib(GL_VIEWPORT_BIT | GL_ENABLE_BIT | GL_POINT_BIT | GL_POLYGON_BIT | GL_COLOR_BUFFER_BIT);
    glViewport(0, 0, kSide, kSide);
    glDisable(GL_DEPTH_TEST);
    glPointSize(1.0f);
    // What the scene enables after the colour sum (GL 2.1 section 3.9 on: texturing, fog,
    // per-fragment operations) or that could discard the point must not touch the sum this pass
    // reads back: a fogged, textured, blended, masked or scissored frame still has vertex colours
    // to compare (the pixels are what is not comparable there).
    for (GLenum cap : {GL_TEXTURE_1D, GL_TEXTURE_2D, GL_TEXTURE_3D, GL_TEXTURE_CUBE_MAP, GL_FOG, GL_BLEND,
                       GL_ALPHA_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST, GL_COLOR_LOGIC_OP, GL_POINT_SMOOTH,
                       GL_MULTISAMPLE, GL_FRAMEBUFFER_SRGB})
      glDisable(cap);
    for (GLenum plane = GL_CLIP_PLANE0; plane <= GL_CLIP_PLANE5; ++plane) glDisable(plane);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    // Flat: the point's colour reaches the fragment as the vertex gave it. Smooth, the pipe
    // interpolates it perspective-correctly, (c / w) * w, which rounds by an ulp where the clip w
    // is not 1 (glVertex4f, a projective modelview). Saved and restored by hand: glPopAttrib of
    // GL_LIGHTING_BIT would also undo the scene's glMaterial calls made between the points.
    glGetIntegerv(GL_SHADE_MODEL, &shade_model_);
    glShadeModel(GL_FLAT);
  }

  void finish_draw() {
    if (pending_ == 0) return;
    glFinish();
    for (std::size_t k = 0; k < pending_; ++k) {
      const GLfloat* px = buffer_ + k * 4;  // row 0 at the bottom, pixel k at (k % side, k / side)
      sums.insert(sums.end(), px, px + 4);
      const GLfloat nan[4] = {NAN, NAN, NAN, NAN};
      std::memcpy(const_cast<GLfloat*>(px), nan, sizeof nan);  // unwritten pixels read as NaN
    }
    glPopAttrib();
    glShadeModel(static_cast<GLenum>(shade_model_));
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(projection_);
    glMatrixMode(static_cast<GLenum>(matrix_mode_));
    pending_ = 0;
  }

  OsmesaBackend& inner_;
  const GLfloat* buffer_;
  bool in_block_ = false;
  std::size_t pending_ = 0;
  GLint matrix_mode_ = GL_MODELVIEW;
  GLint shade_model_ = GL_SMOOTH;
  GLfloat projection_[16];
};

// Mesa 22.3's OSMesaDestroyContext crashes (SIGSEGV) while vbo still holds vertices a finished
// glBegin/glEnd stored, which a scene leaves there when its last frame ended inside
// glBegin/glEnd (that glFinish failed). Flushed first; inside glBegin/glEnd it is a no-op.
void destroy_context(OSMesaContext ctx) {
  glFinish();
  OSMesaDestroyContext(ctx);
}

struct Context {
  OSMesaContext ctx = nullptr;
  std::vector<GLubyte> buffer;
  bool ok = false;
  Context(const scenes::Scene& s) {
    // As the issue fixes it: an RGBA context, a 24-bit depth buffer only with GLUT_DEPTH, over a
    // zeroed GL_UNSIGNED_BYTE buffer of the window size.
    ctx = OSMesaCreateContextExt(OSMESA_RGBA, s.has_depth_buffer() ? 24 : 0, 0, 0, nullptr);
    if (!ctx) return;
    buffer.assign(static_cast<std::size_t>(s.window_width) * s.window_height * 4, 0);
    ok = OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, s.window_width, s.window_height);
  }
  ~Context() {
    if (ctx) destroy_context(ctx);
  }
};

bool uses_separate_specular(const scenes::Scene& scene) {
  for (const Call& c : scene.calls) {
    if (c.fn == Fn::LightModeli && c.args[0].integer == GL_LIGHT_MODEL_COLOR_CONTROL &&
        c.args[1].integer == GL_SEPARATE_SPECULAR_COLOR)
      return true;
    if (c.fn == Fn::LightModelf && c.args[0].integer == GL_LIGHT_MODEL_COLOR_CONTROL &&
        c.args[1].real == double(GL_SEPARATE_SPECULAR_COLOR))
      return true;
    if ((c.fn == Fn::LightModeliv || c.fn == Fn::LightModelfv) && c.args[0].integer == GL_LIGHT_MODEL_COLOR_CONTROL)
      return true;  // whatever the array holds, a pass costs little
  }
  return false;
}

void put_header(wire::Writer& w, ReferenceRun::Status st, const std::string& message) {
  w.pod<uint32_t>(0x46524546);  // "FERF"
  w.pod<uint32_t>(static_cast<uint32_t>(st));
  w.str(message);
}

}  // namespace

namespace {

// One scene, replayed as the options ask: the whole result in the wire format.
wire::Writer run_scene_or_throw(const std::string& path, bool want_feedback, bool want_frames, int bench_repeats);

// Out of memory in the child is the input's size, said in words (never an uncaught
// std::bad_alloc, which aborts): the parent reports it as bad input.
wire::Writer run_scene(const std::string& path, bool want_feedback, bool want_frames, int bench_repeats) {
  try {
    return run_scene_or_throw(path, want_feedback, want_frames, bench_repeats);
  } catch (const std::bad_alloc&) {
    wire::Writer w;
    put_header(w, ReferenceRun::Status::BadInput,
               "out of memory: the reference needs more memory than this machine can give for this scene (the "
               "limits are in the README, under \"Limits and exit codes\")");
    return w;
  }
}

wire::Writer run_scene_or_throw(const std::string& path, bool want_feedback, bool want_frames, int bench_repeats) {
  wire::Writer w;
  scenes::Scene scene;
  try {
    scene = scenes::load_scene(path);
  } catch (const std::exception& e) {
    put_header(w, ReferenceRun::Status::BadInput, e.what());
    return w;
  }

  std::string renderer, version;
  std::vector<uint32_t> errors;
  std::vector<Frame> frames;
  std::vector<float> feedback;
  std::vector<double> frame_seconds;

  // Benchmark: the render pass `bench_repeats` times, each in a fresh context, no glGetError
  // between calls, every frame timed to its glFinish; the first repeat's frames are kept.
  for (int rep = 0; rep < bench_repeats; ++rep) {
    Context c(scene);
    if (!c.ok) {
      put_header(w, ReferenceRun::Status::Failed, "OSMesa context creation failed");
      return w;
    }
    renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    OsmesaBackend b(rep == 0 && want_frames ? &frames : nullptr, scene.window_width, scene.window_height,
                    c.buffer.data(), c.ctx, scene.has_depth_buffer());
    b.time_frames(&frame_seconds);
    ReplayOptions o;
    o.markers = false;
    o.errors = false;
    replay(scene, b, o);
  }
  if (bench_repeats > 0) want_frames = want_feedback = false;

  {
    Context c(scene);
    if (!c.ok) {
      put_header(w, ReferenceRun::Status::Failed, "OSMesa context creation failed");
      return w;
    }
    if (renderer.empty()) {
      renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
      version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    }
    if (want_frames) {
      OsmesaBackend b(&frames, scene.window_width, scene.window_height, c.buffer.data(), c.ctx,
                      scene.has_depth_buffer());
      ReplayOptions o;
      o.markers = false;
      const ReplayLog log = replay(scene, b, o);
      for (GLError e : log.errors) errors.push_back(static_cast<uint32_t>(e));
    }
  }

  if (want_feedback) {
    // Start at a million floats (about 50k triangles) and grow on overflow.
    std::size_t size = std::size_t(1) << 20;
    for (int attempt = 0; attempt < 8; ++attempt, size *= 4) {
      Context c(scene);
      if (!c.ok) {
        put_header(w, ReferenceRun::Status::Failed, "OSMesa context creation failed");
        return w;
      }
      // Unclamped colours: the vertex diff compares what lighting computed, not its clamp.
      auto clamp = reinterpret_cast<ClampColorFn>(OSMesaGetProcAddress("glClampColor"));
      if (clamp) clamp(0x891A /* GL_CLAMP_VERTEX_COLOR */, GL_FALSE);
      if (!raster::fits_in_memory(size * sizeof(GLfloat))) {
        put_header(w, ReferenceRun::Status::BadInput,
                   fmt::format("{}: its feedback needs more than {} MiB, over half of the memory available: too large "
                               "to compare (`render` draws it without feedback)",
                               path, (size * sizeof(GLfloat)) >> 20));
        return w;
      }
      std::vector<GLfloat> buf(size);
      glFeedbackBuffer(static_cast<GLsizei>(buf.size()), GL_3D_COLOR, buf.data());
      glRenderMode(GL_FEEDBACK);
      OsmesaBackend b(nullptr, scene.window_width, scene.window_height, c.buffer.data(), c.ctx, false);
      const ReplayLog log = replay(scene, b);
      if (!want_frames)
        for (GLError e : log.errors) errors.push_back(static_cast<uint32_t>(e));
      const GLint count = glRenderMode(GL_RENDER);
      if (count >= 0) {
        feedback.assign(buf.begin(), buf.begin() + count);
        break;
      }
    }
  }

  // The colour sum (primary + secondary) per vertex, when the scene asks for a separate
  // specular colour: feedback has no secondary colour.
  std::vector<float> color_sums;
  if (want_feedback && uses_separate_specular(scene)) {
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    std::vector<GLfloat> fbuf(std::size_t(ColorSumBackend::kSide) * ColorSumBackend::kSide * 4, NAN);
    if (ctx && OSMesaMakeCurrent(ctx, fbuf.data(), GL_FLOAT, ColorSumBackend::kSide, ColorSumBackend::kSide)) {
      auto clamp = reinterpret_cast<ClampColorFn>(OSMesaGetProcAddress("glClampColor"));
      if (clamp) {
        clamp(0x891A /* GL_CLAMP_VERTEX_COLOR */, GL_FALSE);
        clamp(0x891B /* GL_CLAMP_FRAGMENT_COLOR */, GL_FALSE);
      }
      // The scene's own viewport default is its window; the float buffer is bigger.
      glViewport(0, 0, scene.window_width, scene.window_height);
      OsmesaBackend inner(nullptr, ColorSumBackend::kSide, ColorSumBackend::kSide, nullptr, ctx, false);
      ColorSumBackend b(inner, fbuf.data());
      ReplayOptions o;
      o.markers = false;
      replay(scene, b, o);
      color_sums = std::move(b.sums);
    }
    if (ctx) destroy_context(ctx);
  }

  put_header(w, ReferenceRun::Status::Ok, "");
  w.str(renderer);
  w.str(version);
  w.vec(errors);
  w.vec(feedback);
  w.pod<uint32_t>(static_cast<uint32_t>(frames.size()));
  for (const Frame& f : frames) {
    w.pod<int32_t>(f.width);
    w.pod<int32_t>(f.height);
    w.vec(f.rgba);
    w.vec(f.depth);
  }
  w.vec(color_sums);
  w.vec(frame_seconds);
  return w;
}

bool read_exact(int fd, void* to, std::size_t n) {
  auto* p = static_cast<char*>(to);
  while (n > 0) {
    const ssize_t k = ::read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

bool write_exact(int fd, const void* from, std::size_t n) {
  const auto* p = static_cast<const char*>(from);
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

// The one-shot result on stdout; the exit code (3: stdout would not take it).
int write_result(const wire::Writer& w) {
  return write_exact(STDOUT_FILENO, w.bytes().data(), w.bytes().size()) ? 0 : 3;
}

// --serve: one process for many scenes (ReferenceServer). Requests on stdin, each
// kRequestMagic, uint32 flags (kRequestFeedback, kRequestFrames), int32 bench repeats, uint64
// path length, the path; each answered on stdout by uint64 length and the result as a one-shot
// run writes it. Every scene gets fresh contexts; the driver's screen, loaded once, is what is
// shared. Returns 0 at the end of the requests.
int serve() {
  for (;;) {
    uint32_t magic = 0, flags = 0;
    int32_t bench = 0;
    uint64_t length = 0;
    if (!read_exact(STDIN_FILENO, &magic, sizeof magic)) return 0;  // the parent is done
    if (magic != wire::kRequestMagic || !read_exact(STDIN_FILENO, &flags, sizeof flags) ||
        !read_exact(STDIN_FILENO, &bench, sizeof bench) || !read_exact(STDIN_FILENO, &length, sizeof length) ||
        length > 65536)
      return 4;  // not a request: nothing more can be read in step
    std::string path(length, '\0');
    if (!read_exact(STDIN_FILENO, path.data(), length)) return 4;
    const wire::Writer w = run_scene(path, (flags & wire::kRequestFeedback) != 0, (flags & wire::kRequestFrames) != 0, bench);
    const uint64_t size = w.bytes().size();
    if (!write_exact(STDOUT_FILENO, &size, sizeof size) || !write_exact(STDOUT_FILENO, w.bytes().data(), size)) return 3;
  }
}

}  // namespace

int reference_child_main(int argc, char** argv) {
  std::string path;
  bool want_feedback = true, want_frames = true, serving = false;
  int bench_repeats = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--bench" && i + 1 < argc) bench_repeats = std::max(0, std::atoi(argv[++i]));
    else if (a == "--no-feedback") want_feedback = false;
    else if (a == "--no-frames") want_frames = false;
    else if (a == "--serve") serving = true;
    else path = a;
  }
  if (serving) return serve();
  return write_result(run_scene(path, want_feedback, want_frames, bench_repeats));
}

}  // namespace fl::conformance
