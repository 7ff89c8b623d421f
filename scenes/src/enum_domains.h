// Which values each enum parameter accepts, split four ways:
//  - modelled: fixedlight implements it;
//  - accepted: GL accepts it and fixedlight does not model it, but accepts it all the same
//    (unmodelled.h): the reference replays it, the engine ignores it, and what it can change is
//    known (nothing that is compared, or the pixels of the frames that draw with it);
//  - not modelled: GL (Mesa's compatibility profile, which fixedlight is compared against) accepts it
//    but fixedlight does not implement it, so a scene using it is rejected at parse time;
//  - anything else: GL rejects it with a GL error, so the call is recorded and replayed, and both
//    backends must report the same glGetError.
// The not-modelled lists were taken from probing Mesa 22.3 (OSMesa, llvmpipe, GL 4.5 compatibility)
// with every GL_ value of the headers; tests/mesa_enum_domains_test.cpp re-checks them against the
// installed Mesa.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace fl::scenes::detail {

enum class Domain : uint8_t {
  None,
  Face,               // glMaterial, glColorMaterial, glCullFace, glPolygonMode: GL_FRONT, GL_BACK, ...
  MaterialPname,
  Light,              // GL_LIGHT0..GL_LIGHT7
  LightPname,
  LightModelPname,
  ColorMaterialMode,
  Capability,         // glEnable / glDisable
  ClientState,        // glEnableClientState / glDisableClientState
  ShadeModel,
  FrontFace,
  PolygonMode,
  DepthFunc,
  MatrixMode,
  PrimitiveMode,      // glBegin, glDrawArrays, glDrawElements
  VertexType,
  NormalType,
  ColorType,
  IndexType,
  VertexSize,         // glVertexPointer size: 2, 3, 4
  TexCoordSize,       // glTexCoordPointer size: 1..4
  ColorSize,          // glColorPointer size: 3, 4 (GL_BGRA not modelled)
  Stride,             // gl*Pointer stride: 0..2048 (Mesa's GL_MAX_VERTEX_ATTRIB_STRIDE)
  ClearMask,          // glClear bits
};

struct EnumName {
  uint32_t value;
  std::string_view name;
};

enum class Support : uint8_t { Modelled, Accepted, NotModelled, Invalid };

struct Classification {
  Support support = Support::Invalid;
  std::string_view name;  // the value's name in this domain, when it has one
  std::string_view note;  // for NotModelled: what fixedlight models instead, or a hint
};
// Modelled or accepted: the scene may use it.
inline bool usable(Support s) { return s == Support::Modelled || s == Support::Accepted; }

Classification classify(Domain domain, int64_t value);

// The named values of a domain, for tests and documentation.
std::span<const EnumName> modelled_values(Domain domain);
std::span<const EnumName> not_modelled_values(Domain domain);
std::span<const EnumName> accepted_values(Domain domain);

constexpr int kMaxStride = 2048;

// glClear bits.
constexpr uint32_t kColorBufferBit = 0x4000, kDepthBufferBit = 0x0100, kStencilBufferBit = 0x0400,
                   kAccumBufferBit = 0x0200;

}  // namespace fl::scenes::detail
