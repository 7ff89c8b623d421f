// A parsed scene: the GL 1.x / GLUT call stream that both backends replay.
//
// A scene file is a sequence of C statements (calls and array declarations) that a C compiler
// accepts inside a function body with <GL/gl.h> and <GL/glut.h> included. Parsing turns it into
// the value below; nothing here knows about lighting or rasterization.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fl::scenes {

// 1-based line and column in a named file.
struct SourceLocation {
  std::shared_ptr<const std::string> file;
  uint32_t line = 0;
  uint32_t column = 0;
  std::string str() const;  // "file:line:column"
};

// Element types a declared array can have (C's GL typedefs and plain C types map onto these).
enum class ElementType : uint8_t { Byte, UByte, Short, UShort, Int, UInt, Float, Double };
std::size_t element_size(ElementType t);
std::string_view element_type_name(ElementType t);  // "GLfloat", ...

// `GLfloat name[N] = { ... };` with every initialiser converted to the element type as C does.
struct ArrayDecl {
  std::string name;
  ElementType type = ElementType::Float;
  std::size_t count = 0;              // elements (explicit size, or the initialiser count)
  std::vector<std::byte> storage;     // count * element_size(type) bytes, 8-byte aligned
  SourceLocation where;

  const void* data() const { return storage.data(); }
  template <class T>
  std::span<const T> as() const {
    return {reinterpret_cast<const T*>(storage.data()), count};
  }
  double value(std::size_t i) const;  // element i widened to double
};

// Every call the scene language knows. GL calls first, then GLUT.
enum class Fn : uint16_t {
  // lighting
  Materialf, Materiali, Materialfv, Materialiv,
  Lightf, Lighti, Lightfv, Lightiv,
  LightModelf, LightModeli, LightModelfv, LightModeliv,
  ColorMaterial,
  // state
  Enable, Disable, ShadeModel, FrontFace, CullFace, PolygonMode,
  DepthFunc, DepthMask, Clear, ClearColor, ClearDepth, Viewport, DepthRange,
  PointSize, LineWidth,
  // matrices
  MatrixMode, LoadIdentity, LoadMatrixf, LoadMatrixd, MultMatrixf, MultMatrixd,
  PushMatrix, PopMatrix, Rotatef, Rotated, Translatef, Translated, Scalef, Scaled,
  Frustum, Ortho,
  // immediate mode
  Begin, End,
  Vertex2f, Vertex2d, Vertex3f, Vertex3d, Vertex4f, Vertex4d,
  Vertex2fv, Vertex2dv, Vertex3fv, Vertex3dv, Vertex4fv, Vertex4dv,
  Rectf, Rectd, Recti,
  Normal3f, Normal3d, Normal3fv, Normal3dv,
  Color3f, Color3d, Color3ub, Color4f, Color4d, Color4ub,
  Color3fv, Color3dv, Color3ubv, Color4fv, Color4dv, Color4ubv,
  // vertex arrays
  VertexPointer, NormalPointer, ColorPointer, EnableClientState, DisableClientState,
  DrawArrays, DrawElements, ArrayElement,
  // frame ends
  Flush, Finish,
  // Accepted but not modelled (unmodelled.h): the reference replays them, the engine ignores them.
  // State that cannot change a compared output:
  Hint, DrawBuffer, ReadBuffer, PixelStorei, PixelStoref, ClearIndex,
  TexCoord1f, TexCoord2f, TexCoord3f, TexCoord4f, TexCoord1d, TexCoord2d, TexCoord3d, TexCoord4d,
  TexCoord1fv, TexCoord2fv, TexCoord3fv, TexCoord4fv, TexCoord1dv, TexCoord2dv, TexCoord3dv, TexCoord4dv,
  TexCoordPointer,
  // State that only shows through a capability the engine does not model (the frames that draw
  // with it enabled are not comparable), or, for glColorMask, by itself:
  BlendFunc, AlphaFunc, Fogf, Fogi, Fogfv, Fogiv, LineStipple, PolygonStipple, PolygonOffset, ColorMask,
  StencilFunc, StencilOp, StencilMask, ClearStencil, Scissor, LogicOp, ClipPlane,
  TexEnvf, TexEnvi, TexEnvfv, TexEnviv, TexParameterf, TexParameteri, TexParameterfv, TexParameteriv,
  TexGeni, TexGenf, TexGend, TexGeniv, TexGenfv, TexGendv, BindTexture, DeleteTextures, TexImage1D, TexImage2D,
  // GLU's viewing calls: the parser writes them as the GL calls GLU makes (they are never in
  // Scene::calls), as a recording of a program that calls them has them.
  gluPerspective, gluLookAt, gluOrtho2D,
  // GLUT
  glutInitWindowSize, glutInitDisplayMode, glutSwapBuffers,
  glutSolidSphere, glutWireSphere, glutSolidTorus, glutWireTorus, glutSolidCube, glutWireCube,
  glutSolidCone, glutWireCone, glutSolidTeapot, glutWireTeapot,
  glutSolidTetrahedron, glutWireTetrahedron, glutSolidOctahedron, glutWireOctahedron, glutSolidDodecahedron,
  glutWireDodecahedron, glutSolidIcosahedron, glutWireIcosahedron,
  Count_
};
std::string_view fn_name(Fn f);  // the C name: "glMaterialfv", "glutSolidSphere"

// One argument after C's conversion to the parameter type of the call.
struct Arg {
  enum class Kind : uint8_t { Integer, Real, Array };
  Kind kind = Kind::Integer;
  int64_t integer = 0;    // GLenum, GLbitfield, GLboolean, GLint, GLuint, GLsizei, GLubyte params
  double real = 0.0;      // GLfloat params hold the value already rounded to float; GLdouble as is
  uint32_t array = 0;     // index into Scene::arrays for pointer params
  uint32_t offset = 0;    // pointer params: elements into that array (`&name[k]`, `name + k`); 0 for `name`
  // The pointer a C program would pass: the array's data, `offset` elements in.
  const void* pointer(const std::vector<ArrayDecl>& arrays) const;
};

constexpr std::size_t kMaxArgs = 9;  // glTexImage2D

struct Call {
  Fn fn = Fn::Count_;
  uint8_t argc = 0;
  Arg args[kMaxArgs];
  SourceLocation where;
};

// The GLUT display-mode bits the scene language models.
constexpr uint32_t kGlutRGBA = 0x0000;
constexpr uint32_t kGlutSingle = 0x0000;
constexpr uint32_t kGlutDouble = 0x0002;
constexpr uint32_t kGlutDepth = 0x0010;

// A note the parser has for the user (one per kind, with a count): calls accepted but ignored,
// such as window-system calls or state that cannot change what is compared.
struct SceneNote {
  std::string kind;                // "window-system calls", "texture coordinates", ...
  std::string why;                 // what the engine does with them and why
  std::vector<std::string> names;  // the calls or capabilities of this kind the scene used
  SourceLocation first;            // the first of them
  std::size_t count = 0;           // how many calls
  std::string str() const;         // "file:line:column: note: glHint, glDrawBuffer (3 calls): WHY"
  std::string str(const std::string& where) const;  // the same with another location text
};

// Why a frame's pixels cannot be compared: state fixedlight does not model was in use when the
// frame drew (a texture, fog, blending, ...). The frame is still rendered by both backends; the
// reports say "not comparable: uses GL_TEXTURE_2D" instead of comparing its pixels.
struct FrameComparability {
  std::vector<std::string> uses;  // what was in use, in order of first use: "GL_TEXTURE_2D", "glColorMask"
  bool vertices_too = false;      // something in use also changes vertices (user clip planes)
  bool comparable() const { return uses.empty(); }
};

struct Scene {
  std::string path;
  int window_width = 300;   // glutInitWindowSize, GLUT's default otherwise
  int window_height = 300;
  uint32_t display_mode = kGlutRGBA | kGlutSingle;
  bool has_depth_buffer() const { return (display_mode & kGlutDepth) != 0; }

  std::vector<ArrayDecl> arrays;
  // Every call in file order, GL errors included (the backends replay them and compare glGetError).
  // glutInitWindowSize and glutInitDisplayMode are not in it: they set the fields above.
  std::vector<Call> calls;
  // Frame k is what the framebuffer holds after calls [0, frame_ends[k]) have run. Frames end at
  // glutSwapBuffers/glFlush/glFinish, and at the end of the file if anything was cleared or drawn
  // after the last explicit end. There is always at least one frame.
  std::vector<std::size_t> frame_ends;
  // One per frame.
  std::vector<FrameComparability> frames;
  std::vector<SceneNote> notes;
};

// Whether the engine models a call: false for the accepted but unmodelled calls (glHint,
// glTexCoord2f, glBlendFunc, ...) and for glEnable/glDisable/glEnableClientState/
// glDisableClientState of a capability it accepts without modelling (GL_TEXTURE_2D, GL_FOG,
// GL_TEXTURE_COORD_ARRAY, ...). The engine ignores such a call, so its GL error is not compared.
bool is_modelled(const Call& c);

}  // namespace fl::scenes
