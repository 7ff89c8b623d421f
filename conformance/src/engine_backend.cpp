// Scene calls into the engine's GL machine.
#include "fixedlight/conformance/engine_backend.h"

#include <GL/gl.h>

#include "fixedlight/raster/raster_constants.h"

namespace fl::conformance {
namespace {

using scenes::Arg;
using scenes::ArrayDecl;
using scenes::Call;
using scenes::Fn;

// What a pointer argument gives a callee: the data and how many elements are left from it.
struct Pointer {
  const std::byte* data = nullptr;
  std::size_t elements = 0;
  std::size_t bytes = 0;
};

Pointer pointer(const Arg& a, const std::vector<ArrayDecl>& arrays) {
  const ArrayDecl& d = arrays.at(a.array);
  const std::size_t esz = scenes::element_size(d.type);
  Pointer p;
  p.data = static_cast<const std::byte*>(d.data()) + a.offset * esz;
  p.elements = a.offset <= d.count ? d.count - a.offset : 0;
  p.bytes = p.elements * esz;
  return p;
}

template <class T>
std::span<const T> typed(const Arg& a, const std::vector<ArrayDecl>& arrays) {
  const Pointer p = pointer(a, arrays);
  return {reinterpret_cast<const T*>(p.data), p.elements};
}

// glColor*ub in immediate mode: Mesa's UBYTE_TO_FLOAT table, (float)u / 255.0F; the spec's
// value u/255 rounded to the stored float.
template <Arithmetic A>
float ubyte_color(int64_t u) {
  if constexpr (A == Arithmetic::Float) {
    return static_cast<float>(u) / 255.0f;
  } else {
    return static_cast<float>(static_cast<double>(u) / 255.0);
  }
}

}  // namespace

template <Arithmetic A>
EngineBackend<A>::EngineBackend(const scenes::Scene& scene, const EngineOptions& options)
    : machine_(scene.window_width, scene.window_height),
      feedback_(scene.window_height, A == Arithmetic::Float && options.llvmpipe_program && raster::reference_uses_fma()),
      options_(options) {
  machine_.set_variations(options.variations);
  machine_.set_llvmpipe_program(options.llvmpipe_program);
  if (options.rasterize) rasterizer_.emplace(scene.window_width, scene.window_height, scene.has_depth_buffer());
}

template <Arithmetic A>
void EngineBackend<A>::flush_pending() {
  if (!pending_) return;
  rasterizer_->draw(*pending_, raster::DrawPath::Immediate);
  pending_.reset();
}

template <Arithmetic A>
void EngineBackend<A>::end_frame(int) {
  if (!rasterizer_) return;
  flush_pending();
  frames_.push_back(rasterizer_->framebuffer());
}

template <Arithmetic A>
GLError EngineBackend<A>::take_error(bool inside_begin_end) {
  if (inside_begin_end) return GLError::NoError;
  const GLError e = error_;
  error_ = GLError::NoError;
  return e;
}

namespace {

// Whether vbo appends an immediate-mode primitive of `mode` to one of `count` vertices.
bool mergeable(uint32_t mode, std::size_t count) {
  switch (mode) {
    case GL_POINTS: return true;
    case GL_LINES: return count % 2 == 0;
    case GL_TRIANGLES: return count % 3 == 0;
    case GL_QUADS: return count % 4 == 0;
    default: return false;
  }
}

template <Arithmetic A>
void append(raster::ProcessedDraw<A>& to, const raster::ProcessedDraw<A>& from) {
  to.clip.insert(to.clip.end(), from.clip.begin(), from.clip.end());
  to.lit.insert(to.lit.end(), from.lit.begin(), from.lit.end());
  to.stream_index.insert(to.stream_index.end(), from.stream_index.begin(), from.stream_index.end());
}

}  // namespace

template <Arithmetic A>
void EngineBackend<A>::drawn(std::optional<raster::ProcessedDraw<A>>& d, raster::DrawPath path) {
  if (!d) return;
  feedback_.draw(*d);
  if (rasterizer_) {
    if (path == raster::DrawPath::Immediate && mergeable(d->mode, d->size())) {
      if (pending_ && pending_->mode == d->mode && mergeable(d->mode, pending_->size())) {
        append(*pending_, *d);
      } else {
        flush_pending();
        pending_ = *d;
      }
    } else {
      flush_pending();
      rasterizer_->draw(*d, path);
    }
  }
  if (options_.keep_draws) draws_.push_back(std::move(*d));
}

template <Arithmetic A>
void EngineBackend<A>::call(const Call& c, const std::vector<ArrayDecl>& arrays) {
  auto& m = machine_;
  const auto n = [&](int i) { return c.args[i].integer; };
  const auto u = [&](int i) { return static_cast<uint32_t>(c.args[i].integer); };
  const auto r = [&](int i) { return c.args[i].real; };
  const auto f = [&](int i) { return static_cast<float>(c.args[i].real); };
  std::optional<raster::ProcessedDraw<A>> drawn_out;
  raster::DrawPath path = raster::DrawPath::Immediate;
  // Anything but the next glBegin of the same mode, or a call inside glBegin/glEnd, ends vbo's
  // merging of immediate-mode primitives.
  if (pending_ && !m.inside_begin_end() && !(c.fn == Fn::Begin && u(0) == pending_->mode)) flush_pending();
  switch (c.fn) {
    // ---- lighting
    case Fn::Materialf: record(m.material_f(u(0), u(1), f(2))); break;
    case Fn::Materiali: record(m.material_f(u(0), u(1), static_cast<float>(n(2)))); break;
    case Fn::Materialfv: record(m.material_fv(u(0), u(1), typed<float>(c.args[2], arrays))); break;
    case Fn::Materialiv: record(m.material_iv(u(0), u(1), typed<int32_t>(c.args[2], arrays))); break;
    case Fn::Lightf: record(m.light_f(u(0), u(1), f(2))); break;
    case Fn::Lighti: record(m.light_i(u(0), u(1), static_cast<int32_t>(n(2)))); break;
    case Fn::Lightfv: record(m.light_fv(u(0), u(1), typed<float>(c.args[2], arrays))); break;
    case Fn::Lightiv: record(m.light_iv(u(0), u(1), typed<int32_t>(c.args[2], arrays))); break;
    case Fn::LightModelf: record(m.light_model_f(u(0), f(1))); break;
    case Fn::LightModeli: record(m.light_model_i(u(0), static_cast<int32_t>(n(1)))); break;
    case Fn::LightModelfv: record(m.light_model_fv(u(0), typed<float>(c.args[1], arrays))); break;
    case Fn::LightModeliv: record(m.light_model_iv(u(0), typed<int32_t>(c.args[1], arrays))); break;
    case Fn::ColorMaterial: record(m.color_material(u(0), u(1))); break;
    // ---- state
    case Fn::Enable: record(m.enable(u(0), true)); break;
    case Fn::Disable: record(m.enable(u(0), false)); break;
    case Fn::ShadeModel: record(m.shade_model(u(0))); break;
    case Fn::FrontFace: record(m.front_face(u(0))); break;
    case Fn::CullFace: record(m.cull_face(u(0))); break;
    case Fn::PolygonMode: record(m.polygon_mode(u(0), u(1))); break;
    case Fn::DepthFunc: record(m.depth_func(u(0))); break;
    case Fn::DepthMask: record(m.depth_mask(n(0) != 0)); break;
    case Fn::Clear: {
      raster::ClearRequest req;
      const GLError e = m.clear(u(0), &req);
      record(e);
      if (e == GLError::NoError && rasterizer_) rasterizer_->clear(req, m.raster());
      break;
    }
    case Fn::ClearColor: record(m.clear_color(f(0), f(1), f(2), f(3))); break;
    case Fn::ClearDepth: record(m.clear_depth(r(0))); break;
    case Fn::Viewport:
      record(m.viewport(static_cast<int>(n(0)), static_cast<int>(n(1)), static_cast<int>(n(2)),
                        static_cast<int>(n(3))));
      break;
    case Fn::DepthRange: record(m.depth_range(r(0), r(1))); break;
    case Fn::PointSize: record(m.point_size(f(0))); break;
    case Fn::LineWidth: record(m.line_width(f(0))); break;
    // ---- matrices
    case Fn::MatrixMode: record(m.matrix_mode(u(0))); break;
    case Fn::LoadIdentity: record(m.load_identity()); break;
    case Fn::LoadMatrixf:
    case Fn::MultMatrixf: {
      const auto v = typed<float>(c.args[0], arrays);
      double d16[16];
      for (int i = 0; i < 16; ++i) d16[i] = v[i];
      record(c.fn == Fn::LoadMatrixf ? m.load_matrix(d16) : m.mult_matrix(d16));
      break;
    }
    case Fn::LoadMatrixd:
    case Fn::MultMatrixd: {
      const auto v = typed<double>(c.args[0], arrays);
      double d16[16];
      for (int i = 0; i < 16; ++i) d16[i] = v[i];
      record(c.fn == Fn::LoadMatrixd ? m.load_matrix(d16) : m.mult_matrix(d16));
      break;
    }
    case Fn::PushMatrix: record(m.push_matrix()); break;
    case Fn::PopMatrix: record(m.pop_matrix()); break;
    case Fn::Rotatef: case Fn::Rotated: record(m.rotate(r(0), r(1), r(2), r(3))); break;
    case Fn::Translatef: case Fn::Translated: record(m.translate(r(0), r(1), r(2))); break;
    case Fn::Scalef: case Fn::Scaled: record(m.scale(r(0), r(1), r(2))); break;
    case Fn::Frustum: record(m.frustum(r(0), r(1), r(2), r(3), r(4), r(5))); break;
    case Fn::Ortho: record(m.ortho(r(0), r(1), r(2), r(3), r(4), r(5))); break;
    // ---- immediate mode
    case Fn::Begin: record(m.begin(u(0))); break;
    case Fn::End: record(m.end(&drawn_out)); break;
    case Fn::Vertex2f: case Fn::Vertex2d: m.vertex(T(r(0)), T(r(1)), T(0), T(1)); break;
    case Fn::Vertex3f: case Fn::Vertex3d: m.vertex(T(r(0)), T(r(1)), T(r(2)), T(1)); break;
    case Fn::Vertex4f: case Fn::Vertex4d: m.vertex(T(r(0)), T(r(1)), T(r(2)), T(r(3))); break;
    case Fn::Vertex2fv: { auto v = typed<float>(c.args[0], arrays); m.vertex(T(v[0]), T(v[1]), T(0), T(1)); break; }
    case Fn::Vertex3fv: { auto v = typed<float>(c.args[0], arrays); m.vertex(T(v[0]), T(v[1]), T(v[2]), T(1)); break; }
    case Fn::Vertex4fv: { auto v = typed<float>(c.args[0], arrays); m.vertex(T(v[0]), T(v[1]), T(v[2]), T(v[3])); break; }
    case Fn::Vertex2dv: { auto v = typed<double>(c.args[0], arrays); m.vertex(T(v[0]), T(v[1]), T(0), T(1)); break; }
    case Fn::Vertex3dv: { auto v = typed<double>(c.args[0], arrays); m.vertex(T(v[0]), T(v[1]), T(v[2]), T(1)); break; }
    case Fn::Vertex4dv: { auto v = typed<double>(c.args[0], arrays); m.vertex(T(v[0]), T(v[1]), T(v[2]), T(v[3])); break; }
    case Fn::Normal3f: case Fn::Normal3d: m.normal(T(r(0)), T(r(1)), T(r(2))); break;
    case Fn::Normal3fv: { auto v = typed<float>(c.args[0], arrays); m.normal(T(v[0]), T(v[1]), T(v[2])); break; }
    case Fn::Normal3dv: { auto v = typed<double>(c.args[0], arrays); m.normal(T(v[0]), T(v[1]), T(v[2])); break; }
    case Fn::Color3f: case Fn::Color3d: m.color({f(0), f(1), f(2), 1.0f}); break;
    case Fn::Color4f: case Fn::Color4d: m.color({f(0), f(1), f(2), f(3)}); break;
    case Fn::Color3ub: m.color({ubyte_color<A>(n(0)), ubyte_color<A>(n(1)), ubyte_color<A>(n(2)), 1.0f}); break;
    case Fn::Color4ub:
      m.color({ubyte_color<A>(n(0)), ubyte_color<A>(n(1)), ubyte_color<A>(n(2)), ubyte_color<A>(n(3))});
      break;
    case Fn::Color3fv: { auto v = typed<float>(c.args[0], arrays); m.color({v[0], v[1], v[2], 1.0f}); break; }
    case Fn::Color4fv: { auto v = typed<float>(c.args[0], arrays); m.color({v[0], v[1], v[2], v[3]}); break; }
    case Fn::Color3dv: {
      auto v = typed<double>(c.args[0], arrays);
      m.color({float(v[0]), float(v[1]), float(v[2]), 1.0f});
      break;
    }
    case Fn::Color4dv: {
      auto v = typed<double>(c.args[0], arrays);
      m.color({float(v[0]), float(v[1]), float(v[2]), float(v[3])});
      break;
    }
    case Fn::Color3ubv: {
      auto v = typed<uint8_t>(c.args[0], arrays);
      m.color({ubyte_color<A>(v[0]), ubyte_color<A>(v[1]), ubyte_color<A>(v[2]), 1.0f});
      break;
    }
    case Fn::Color4ubv: {
      auto v = typed<uint8_t>(c.args[0], arrays);
      m.color({ubyte_color<A>(v[0]), ubyte_color<A>(v[1]), ubyte_color<A>(v[2]), ubyte_color<A>(v[3])});
      break;
    }
    // ---- client arrays
    case Fn::VertexPointer: {
      const Pointer p = pointer(c.args[3], arrays);
      record(m.vertex_pointer(static_cast<int>(n(0)), u(1), static_cast<int>(n(2)), p.data, p.bytes));
      break;
    }
    case Fn::NormalPointer: {
      const Pointer p = pointer(c.args[2], arrays);
      record(m.normal_pointer(u(0), static_cast<int>(n(1)), p.data, p.bytes));
      break;
    }
    case Fn::ColorPointer: {
      const Pointer p = pointer(c.args[3], arrays);
      record(m.color_pointer(static_cast<int>(n(0)), u(1), static_cast<int>(n(2)), p.data, p.bytes));
      break;
    }
    case Fn::EnableClientState: record(m.client_state(u(0), true)); break;
    case Fn::DisableClientState: record(m.client_state(u(0), false)); break;
    case Fn::DrawArrays:
      record(m.draw_arrays(u(0), static_cast<int>(n(1)), static_cast<int>(n(2)), &drawn_out));
      path = raster::DrawPath::Arrays;
      break;
    case Fn::DrawElements: {
      const Pointer p = pointer(c.args[3], arrays);
      record(m.draw_elements(u(0), static_cast<int>(n(1)), u(2), p.data, p.bytes, &drawn_out));
      path = raster::DrawPath::Elements;
      break;
    }
    case Fn::ArrayElement: record(m.array_element(static_cast<int>(n(0)))); break;
    // ---- frame ends and GLUT calls without GL state
    case Fn::Flush:
    case Fn::Finish:
      if (m.inside_begin_end()) record(GLError::InvalidOperation);
      break;
    default:
      break;  // glutSwapBuffers and the window set-up calls change no GL state
  }
  drawn(drawn_out, path);
}

template <Arithmetic A>
EngineRun<A> run_engine(const scenes::Scene& scene, const EngineOptions& options) {
  EngineBackend<A> backend(scene, options);
  EngineRun<A> run;
  run.log = replay(scene, backend);
  run.feedback = backend.feedback().take();
  run.draws = std::move(backend.draws());
  run.frames = std::move(backend.frames());
  run.final_state = backend.machine();
  return run;
}

template class EngineBackend<Arithmetic::Float>;
template class EngineBackend<Arithmetic::Spec>;
template EngineRun<Arithmetic::Float> run_engine<Arithmetic::Float>(const scenes::Scene&, const EngineOptions&);
template EngineRun<Arithmetic::Spec> run_engine<Arithmetic::Spec>(const scenes::Scene&, const EngineOptions&);

}  // namespace fl::conformance
