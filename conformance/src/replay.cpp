// The replay loop shared by the engine and the OSMesa reference.
#include "fixedlight/conformance/replay.h"

#include <chrono>

#include <fmt/format.h>

#include <GL/gl.h>

#include <cmath>
#include <cstring>

namespace fl::conformance {
namespace {

using scenes::Arg;
using scenes::ArrayDecl;
using scenes::Call;
using scenes::ElementType;
using scenes::Fn;

Arg integer(int64_t v) {
  Arg a;
  a.kind = Arg::Kind::Integer;
  a.integer = v;
  return a;
}

Arg array(uint32_t index) {
  Arg a;
  a.kind = Arg::Kind::Array;
  a.array = index;
  return a;
}

Call make_call(Fn fn, std::initializer_list<Arg> args, const scenes::SourceLocation& where) {
  Call c;
  c.fn = fn;
  c.where = where;
  for (const Arg& a : args) c.args[c.argc++] = a;
  return c;
}

template <class T>
uint32_t add_array(std::vector<ArrayDecl>& arrays, ElementType type, const std::vector<T>& values) {
  ArrayDecl d;
  d.name = "<glut>";
  d.type = type;
  d.count = values.size();
  d.storage.resize(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(d.storage.data(), values.data(), d.storage.size());
  arrays.push_back(std::move(d));
  return static_cast<uint32_t>(arrays.size() - 1);
}

bool is_shape(Fn f) {
  switch (f) {
    case Fn::glutSolidSphere: case Fn::glutWireSphere: case Fn::glutSolidTorus:
    case Fn::glutWireTorus: case Fn::glutSolidCube: case Fn::glutWireCube:
    case Fn::glutSolidCone: case Fn::glutWireCone: case Fn::glutSolidTeapot:
    case Fn::glutWireTeapot: case Fn::glutSolidTetrahedron: case Fn::glutWireTetrahedron:
    case Fn::glutSolidOctahedron: case Fn::glutWireOctahedron: case Fn::glutSolidDodecahedron:
    case Fn::glutWireDodecahedron: case Fn::glutSolidIcosahedron: case Fn::glutWireIcosahedron:
      return true;
    default:
      return false;
  }
}

}  // namespace

ReplayLog replay(const scenes::Scene& scene, Backend& backend, const ReplayOptions& options) {
  ReplayLog log;
  log.errors.reserve(scene.calls.size());
  std::vector<ArrayDecl> shape_arrays;  // kept alive: pointers into them stay bound after a shape
  double first_solid_teapot = NAN, first_wire_teapot = NAN;
  bool inside_begin = false;
  std::size_t frame = 0;
  auto end_frames_at = [&](std::size_t calls_done) {
    while (frame < scene.frame_ends.size() && scene.frame_ends[frame] == calls_done) {
      log.frame_draws.push_back(log.draws);
      backend.end_frame(static_cast<int>(frame++));
    }
  };
  auto marker = [&] {
    if (options.markers && !inside_begin) backend.pass_through(log.draws);
    if (!inside_begin) ++log.draws;
  };

  end_frames_at(0);
  const auto start = std::chrono::steady_clock::now();
  const auto over_time = [&] {
    return options.time_limit_seconds > 0.0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > options.time_limit_seconds;
  };
  for (std::size_t i = 0; i < scene.calls.size(); ++i) {
    const Call& c = scene.calls[i];
    if (over_time())
      throw TimeLimitExceeded(fmt::format("{}: stopped before this call: the scene ran past its time limit of {} s",
                                          c.where.str(), options.time_limit_seconds));
    if (is_shape(c.fn)) {
      const scenes::ShapeMesh mesh = scenes::glut_shape(c, &first_solid_teapot, &first_wire_teapot);
      if (!mesh.draws.empty() && !inside_begin) {
        // freeglut's GL 1.1 client-array sequence (see glut_shapes.h).
        const uint32_t pos = add_array(shape_arrays, ElementType::Float, mesh.positions);
        const uint32_t nrm = add_array(shape_arrays, ElementType::Float, mesh.normals);
        backend.call(make_call(Fn::EnableClientState, {integer(GL_VERTEX_ARRAY)}, c.where), shape_arrays);
        backend.call(make_call(Fn::EnableClientState, {integer(GL_NORMAL_ARRAY)}, c.where), shape_arrays);
        backend.call(make_call(Fn::VertexPointer, {integer(3), integer(GL_FLOAT), integer(0), array(pos)}, c.where),
                     shape_arrays);
        backend.call(make_call(Fn::NormalPointer, {integer(GL_FLOAT), integer(0), array(nrm)}, c.where),
                     shape_arrays);
        if (!mesh.texcoords.empty()) {
          const uint32_t tc = add_array(shape_arrays, ElementType::Float, mesh.texcoords);
          backend.texcoord_array(shape_arrays[tc].as<float>().data(), true);
        }
        for (const scenes::ShapeDraw& d : mesh.draws) {
          marker();
          if (d.indices.empty()) {
            backend.call(make_call(Fn::DrawArrays, {integer(d.mode), integer(d.first), integer(d.count)}, c.where),
                         shape_arrays);
          } else {
            std::vector<uint16_t> idx(d.indices.begin(), d.indices.end());
            const uint32_t ia = add_array(shape_arrays, ElementType::UShort, idx);
            backend.call(make_call(Fn::DrawElements,
                                   {integer(d.mode), integer(static_cast<int64_t>(idx.size())),
                                    integer(GL_UNSIGNED_SHORT), array(ia)},
                                   c.where),
                         shape_arrays);
          }
        }
        backend.call(make_call(Fn::DisableClientState, {integer(GL_VERTEX_ARRAY)}, c.where), shape_arrays);
        backend.call(make_call(Fn::DisableClientState, {integer(GL_NORMAL_ARRAY)}, c.where), shape_arrays);
        if (!mesh.texcoords.empty()) backend.texcoord_array(nullptr, false);
      } else if (!mesh.draws.empty()) {
        // Inside glBegin/glEnd freeglut's array calls are GL errors; issue them so both sides
        // report the same error.
        backend.call(make_call(Fn::EnableClientState, {integer(GL_VERTEX_ARRAY)}, c.where), shape_arrays);
      }
    } else {
      if (c.fn == Fn::Begin || c.fn == Fn::DrawArrays || c.fn == Fn::DrawElements || c.fn == Fn::Rectf ||
          c.fn == Fn::Rectd || c.fn == Fn::Recti)
        marker();
      backend.call(c, scene.arrays);
      if (c.fn == Fn::Begin && !inside_begin && c.args[0].integer >= 0 && c.args[0].integer <= GL_POLYGON)
        inside_begin = true;
      else if (c.fn == Fn::End)
        inside_begin = false;
    }
    if (options.errors) log.errors.push_back(backend.take_error(inside_begin));
    end_frames_at(i + 1);
  }
  // The last call counts too: nothing is written from a run that went past its limit.
  if (over_time() && !scene.calls.empty())
    throw TimeLimitExceeded(fmt::format("{}: the scene ran past its time limit of {} s in this call, its last",
                                        scene.calls.back().where.str(), options.time_limit_seconds));
  return log;
}

}  // namespace fl::conformance
