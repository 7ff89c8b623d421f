// The one table of calls the scene language knows: C name, Fn, and the exact parameter types of the
// C prototypes in <GL/gl.h> and <GL/freeglut_std.h> (checked by tests/call_table_test.cpp, which
// compiles the table back into C against those headers).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "const_expr.h"
#include "enum_domains.h"
#include "fixedlight/scenes/scene.h"

namespace fl::scenes::detail {

// A parameter's C type. GL typedefs are kept apart from the C types they name (GLclampf vs GLfloat,
// int vs GLint) only so that messages quote the prototype.
enum class Param : uint8_t {
  Enum, Bitfield, Boolean, Int, Sizei, UByte, UShort, UInt, Float, ClampF, Double, ClampD,
  CInt, CUInt, CDouble,                                   // GLUT's plain C parameters
  PtrFloat, PtrDouble, PtrInt, PtrUInt, PtrUByte, PtrVoid,  // const GLfloat *, ..., const GLvoid *
};

constexpr bool is_pointer(Param p) { return p >= Param::PtrFloat; }
std::string_view param_spelling(Param p);  // "GLenum", "const GLfloat *"
Scalar param_scalar(Param p);              // the C type an argument converts to (non-pointers)
std::optional<ElementType> pointee(Param p);  // element type a typed pointer needs; nullopt for void*

struct ParamInfo {
  Param type = Param::Int;
  std::string_view name;
  Domain domain = Domain::None;
};

enum CallFlags : uint8_t {
  kDraws = 1,       // clears or draws: the end of the file then ends one more frame
  kEndsFrame = 2,   // glutSwapBuffers, glFlush, glFinish
  kGlutInit = 4,    // glutInitWindowSize, glutInitDisplayMode: configure the Scene, not recorded
  kGlutShape = 8,   // glutSolidSphere, ...: binds GLUT's own vertex and normal arrays
  kUnmodelled = 16, // accepted, not modelled: the engine ignores it (unmodelled.h says what it can change)
  kGlu = 32,        // a GLU call: the parser records the GL calls GLU makes instead (glu_matrices.h)
};

struct FnInfo {
  std::string_view name;
  Fn fn = Fn::Count_;
  uint8_t argc = 0;
  ParamInfo params[kMaxArgs] = {};
  uint8_t reads = 0;  // values a vector call reads through its pointer when that does not depend on a pname
  uint8_t flags = 0;
};

std::span<const FnInfo> calls();         // indexed by Fn
const FnInfo& call_info(Fn fn);
const FnInfo* find_call(std::string_view name);

}  // namespace fl::scenes::detail
