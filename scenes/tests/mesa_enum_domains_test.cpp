// Re-checks the parser's split of enum values (modelled / accepted / not modelled / GL error)
// against the installed Mesa: every value the parser records as a GL error must be one Mesa
// rejects with GL_INVALID_ENUM (what a GL 1.x implementation reports), and every modelled value
// or accepted value must be one Mesa accepts. Values are all the numeric GL_/GLU_/GLUT_ macros of the headers.
#include <catch2/catch.hpp>

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "const_expr.h"
#include "enum_domains.h"
#include "gl_names.h"

using namespace fl::scenes::detail;

namespace {

class MesaContext {
 public:
  MesaContext() {
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    REQUIRE(context_ != nullptr);
    REQUIRE(OSMesaMakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, 4, 4));
  }
  ~MesaContext() { OSMesaDestroyContext(context_); }
  MesaContext(const MesaContext&) = delete;
  MesaContext& operator=(const MesaContext&) = delete;

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> pixels_ = std::vector<unsigned char>(4 * 4 * 4);
};

void drain() {
  while (glGetError() != GL_NO_ERROR) {
  }
}

// The error Mesa reports for `call`, the state undone afterwards by `undo`.
GLenum mesa_error(const std::function<void()>& call, const std::function<void()>& undo = {}) {
  drain();
  call();
  const GLenum e = glGetError();
  drain();
  if (undo) undo();
  drain();
  return e;
}

std::vector<uint32_t> header_values() {
  std::set<uint32_t> values;
  for (const HeaderMacro& m : header_macros()) {
    if (m.value.empty() || m.value.starts_with('-')) continue;
    try {
      const CValue v = parse_number(m.value);
      if (v.is_integer() && v.bits <= 0xFFFFFFFFu) values.insert(static_cast<uint32_t>(v.bits));
    } catch (const EvalError&) {
    }
  }
  for (uint32_t extra : {0x7FFFFFFFu, 0xFFFFFFFFu, 0x12345u}) values.insert(extra);
  return {values.begin(), values.end()};
}

struct Probe {
  const char* what;
  Domain domain;
  std::function<GLenum(uint32_t)> error;
};

}  // namespace

TEST_CASE("enum values the parser records are GL_INVALID_ENUM in Mesa, modelled ones are accepted",
          "[scenes][mesa][not-modelled]") {
  MesaContext context;
  static float zeros[64] = {};
  static float single_color[4] = {static_cast<float>(GL_SINGLE_COLOR), 0, 0, 0};
  static GLuint index[4] = {};
  const std::vector<Probe> probes = {
      {"glMaterialfv face", Domain::Face, [](uint32_t v) { return mesa_error([&] { glMaterialfv(v, GL_AMBIENT, zeros); }); }},
      {"glColorMaterial face", Domain::Face,
       [](uint32_t v) { return mesa_error([&] { glColorMaterial(v, GL_AMBIENT); }); }},
      {"glCullFace", Domain::Face, [](uint32_t v) { return mesa_error([&] { glCullFace(v); }); }},
      {"glPolygonMode face", Domain::Face,
       [](uint32_t v) { return mesa_error([&] { glPolygonMode(v, GL_FILL); }); }},
      {"glMaterialfv pname", Domain::MaterialPname,
       [](uint32_t v) { return mesa_error([&] { glMaterialfv(GL_FRONT, v, zeros); }); }},
      {"glLightfv light", Domain::Light, [](uint32_t v) { return mesa_error([&] { glLightfv(v, GL_AMBIENT, zeros); }); }},
      {"glLightfv pname", Domain::LightPname,
       [](uint32_t v) { return mesa_error([&] { glLightfv(GL_LIGHT0, v, zeros); }); }},
      {"glLightModelfv pname", Domain::LightModelPname,
       [](uint32_t v) { return mesa_error([&] { glLightModelfv(v, single_color); }); }},
      {"glColorMaterial mode", Domain::ColorMaterialMode,
       [](uint32_t v) { return mesa_error([&] { glColorMaterial(GL_FRONT, v); }); }},
      {"glEnable", Domain::Capability,
       [](uint32_t v) { return mesa_error([&] { glEnable(v); }, [&] { glDisable(v); }); }},
      {"glDisable", Domain::Capability, [](uint32_t v) { return mesa_error([&] { glDisable(v); }); }},
      {"glEnableClientState", Domain::ClientState,
       [](uint32_t v) { return mesa_error([&] { glEnableClientState(v); }, [&] { glDisableClientState(v); }); }},
      {"glShadeModel", Domain::ShadeModel, [](uint32_t v) { return mesa_error([&] { glShadeModel(v); }); }},
      {"glFrontFace", Domain::FrontFace, [](uint32_t v) { return mesa_error([&] { glFrontFace(v); }); }},
      {"glPolygonMode mode", Domain::PolygonMode,
       [](uint32_t v) { return mesa_error([&] { glPolygonMode(GL_FRONT_AND_BACK, v); }); }},
      {"glDepthFunc", Domain::DepthFunc, [](uint32_t v) { return mesa_error([&] { glDepthFunc(v); }); }},
      {"glMatrixMode", Domain::MatrixMode,
       [](uint32_t v) { return mesa_error([&] { glMatrixMode(v); }, [] { glMatrixMode(GL_MODELVIEW); }); }},
      {"glBegin", Domain::PrimitiveMode, [](uint32_t v) { return mesa_error([&] { glBegin(v); glEnd(); }); }},
      {"glDrawArrays", Domain::PrimitiveMode, [](uint32_t v) { return mesa_error([&] { glDrawArrays(v, 0, 0); }); }},
      {"glDrawElements mode", Domain::PrimitiveMode,
       [](uint32_t v) { return mesa_error([&] { glDrawElements(v, 1, GL_UNSIGNED_INT, index); }); }},
      {"glVertexPointer type", Domain::VertexType,
       [](uint32_t v) { return mesa_error([&] { glVertexPointer(4, v, 0, zeros); }); }},
      {"glNormalPointer type", Domain::NormalType,
       [](uint32_t v) { return mesa_error([&] { glNormalPointer(v, 0, zeros); }); }},
      {"glColorPointer type", Domain::ColorType,
       [](uint32_t v) { return mesa_error([&] { glColorPointer(4, v, 0, zeros); }); }},
      {"glDrawElements type", Domain::IndexType,
       [](uint32_t v) { return mesa_error([&] { glDrawElements(GL_POINTS, 1, v, index); }); }},
  };
  const std::vector<uint32_t> values = header_values();
  REQUIRE(values.size() > 3000);
  for (const Probe& p : probes) {
    std::size_t modelled = 0, accepted = 0, not_modelled = 0, invalid = 0;
    for (const uint32_t v : values) {
      const Classification c = classify(p.domain, v);
      const GLenum e = p.error(v);
      INFO(p.what << " 0x" << std::hex << v << " (Mesa error 0x" << e << ")");
      switch (c.support) {
        case Support::Modelled:
          ++modelled;
          CHECK(e == GL_NO_ERROR);
          break;
        case Support::Invalid:
          ++invalid;
          CHECK(e == GL_INVALID_ENUM);
          break;
        case Support::Accepted:  // GL accepts it, fixedlight does not model it
          ++accepted;
          CHECK(e == GL_NO_ERROR);
          break;
        case Support::NotModelled: ++not_modelled; break;
      }
    }
    INFO(p.what);
    CHECK(modelled == modelled_values(p.domain).size());
    CHECK(accepted == accepted_values(p.domain).size());
    CHECK(not_modelled <= not_modelled_values(p.domain).size());
    CHECK(invalid > 0);
  }
}

TEST_CASE("integer-valued domains against Mesa: sizes, strides, clear bits", "[scenes][mesa][not-modelled]") {
  MesaContext context;
  static float zeros[64] = {};
  for (int64_t v = -2; v <= 12; ++v) {
    INFO("size " << v);
    const GLenum vertex = mesa_error([&] { glVertexPointer(static_cast<GLint>(v), GL_FLOAT, 0, zeros); });
    CHECK((classify(Domain::VertexSize, v).support == Support::Modelled) == (vertex == GL_NO_ERROR));
    if (vertex != GL_NO_ERROR) CHECK(vertex == GL_INVALID_VALUE);
    const GLenum color = mesa_error([&] { glColorPointer(static_cast<GLint>(v), GL_FLOAT, 0, zeros); });
    CHECK((classify(Domain::ColorSize, v).support == Support::Modelled) == (color == GL_NO_ERROR));
    if (color != GL_NO_ERROR) CHECK(color == GL_INVALID_VALUE);
  }
  CHECK(mesa_error([&] { glColorPointer(GL_BGRA, GL_UNSIGNED_BYTE, 0, zeros); }) == GL_NO_ERROR);
  CHECK(classify(Domain::ColorSize, GL_BGRA).support == Support::NotModelled);

  for (int64_t stride : {-1, 0, 1, 12, 2048, 2049, 4096}) {
    INFO("stride " << stride);
    const GLenum e = mesa_error([&] { glNormalPointer(GL_FLOAT, static_cast<GLsizei>(stride), zeros); });
    const Support s = classify(Domain::Stride, stride).support;
    if (s == Support::Modelled) CHECK(e == GL_NO_ERROR);
    if (s == Support::Invalid) CHECK(e == GL_INVALID_VALUE);
    if (s == Support::NotModelled) CHECK(e == GL_INVALID_VALUE);  // Mesa's GL 4.4 limit, not GL 1.x's
  }

  for (int bit = 0; bit < 32; ++bit) {
    const uint32_t mask = 1u << bit;
    INFO("clear bit 0x" << std::hex << mask);
    const GLenum e = mesa_error([&] { glClear(mask); });
    const Support s = classify(Domain::ClearMask, mask).support;
    if (s == Support::Invalid) CHECK(e == GL_INVALID_VALUE);
    else CHECK(e == GL_NO_ERROR);
  }
}
