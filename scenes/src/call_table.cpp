#include "call_table.h"

#include <array>
#include <initializer_list>

namespace fl::scenes::detail {

std::string_view param_spelling(Param p) {
  switch (p) {
    case Param::Enum: return "GLenum";
    case Param::Bitfield: return "GLbitfield";
    case Param::Boolean: return "GLboolean";
    case Param::Int: return "GLint";
    case Param::Sizei: return "GLsizei";
    case Param::UByte: return "GLubyte";
    case Param::Float: return "GLfloat";
    case Param::ClampF: return "GLclampf";
    case Param::Double: return "GLdouble";
    case Param::ClampD: return "GLclampd";
    case Param::CInt: return "int";
    case Param::CUInt: return "unsigned int";
    case Param::CDouble: return "double";
    case Param::PtrFloat: return "const GLfloat *";
    case Param::PtrDouble: return "const GLdouble *";
    case Param::PtrInt: return "const GLint *";
    case Param::PtrUByte: return "const GLubyte *";
    case Param::PtrVoid: return "const GLvoid *";
  }
  return "?";
}

Scalar param_scalar(Param p) {
  switch (p) {
    case Param::Enum:
    case Param::Bitfield:
    case Param::CUInt: return Scalar::UInt;
    case Param::Boolean:
    case Param::UByte: return Scalar::UChar;
    case Param::Int:
    case Param::Sizei:
    case Param::CInt: return Scalar::Int;
    case Param::Float:
    case Param::ClampF: return Scalar::Float;
    default: return Scalar::Double;
  }
}

std::optional<ElementType> pointee(Param p) {
  switch (p) {
    case Param::PtrFloat: return ElementType::Float;
    case Param::PtrDouble: return ElementType::Double;
    case Param::PtrInt: return ElementType::Int;
    case Param::PtrUByte: return ElementType::UByte;
    default: return std::nullopt;
  }
}

namespace {

using P = ParamInfo;
using D = Domain;
constexpr Param E = Param::Enum, F = Param::Float, Dbl = Param::Double, I = Param::Int, Pf = Param::PtrFloat,
                Pd = Param::PtrDouble, Pi = Param::PtrInt, Pub = Param::PtrUByte, Pv = Param::PtrVoid,
                Ub = Param::UByte;

constexpr FnInfo fn(std::string_view name, Fn f, std::initializer_list<ParamInfo> params, uint8_t reads = 0,
                    uint8_t flags = 0) {
  FnInfo info;
  info.name = name;
  info.fn = f;
  info.argc = static_cast<uint8_t>(params.size());
  std::size_t i = 0;
  for (const ParamInfo& p : params) info.params[i++] = p;
  info.reads = reads;
  info.flags = flags;
  return info;
}

// Order follows enum class Fn; a static_assert below checks it.
constexpr std::array kCalls = {
    // lighting
    fn("glMaterialf", Fn::Materialf, {P{E, "face", D::Face}, P{E, "pname", D::MaterialPname}, P{F, "param"}}),
    fn("glMateriali", Fn::Materiali, {P{E, "face", D::Face}, P{E, "pname", D::MaterialPname}, P{I, "param"}}),
    fn("glMaterialfv", Fn::Materialfv, {P{E, "face", D::Face}, P{E, "pname", D::MaterialPname}, P{Pf, "params"}}),
    fn("glMaterialiv", Fn::Materialiv, {P{E, "face", D::Face}, P{E, "pname", D::MaterialPname}, P{Pi, "params"}}),
    fn("glLightf", Fn::Lightf, {P{E, "light", D::Light}, P{E, "pname", D::LightPname}, P{F, "param"}}),
    fn("glLighti", Fn::Lighti, {P{E, "light", D::Light}, P{E, "pname", D::LightPname}, P{I, "param"}}),
    fn("glLightfv", Fn::Lightfv, {P{E, "light", D::Light}, P{E, "pname", D::LightPname}, P{Pf, "params"}}),
    fn("glLightiv", Fn::Lightiv, {P{E, "light", D::Light}, P{E, "pname", D::LightPname}, P{Pi, "params"}}),
    fn("glLightModelf", Fn::LightModelf, {P{E, "pname", D::LightModelPname}, P{F, "param"}}),
    fn("glLightModeli", Fn::LightModeli, {P{E, "pname", D::LightModelPname}, P{I, "param"}}),
    fn("glLightModelfv", Fn::LightModelfv, {P{E, "pname", D::LightModelPname}, P{Pf, "params"}}),
    fn("glLightModeliv", Fn::LightModeliv, {P{E, "pname", D::LightModelPname}, P{Pi, "params"}}),
    fn("glColorMaterial", Fn::ColorMaterial, {P{E, "face", D::Face}, P{E, "mode", D::ColorMaterialMode}}),
    // state
    fn("glEnable", Fn::Enable, {P{E, "cap", D::Capability}}),
    fn("glDisable", Fn::Disable, {P{E, "cap", D::Capability}}),
    fn("glShadeModel", Fn::ShadeModel, {P{E, "mode", D::ShadeModel}}),
    fn("glFrontFace", Fn::FrontFace, {P{E, "mode", D::FrontFace}}),
    fn("glCullFace", Fn::CullFace, {P{E, "mode", D::Face}}),
    fn("glPolygonMode", Fn::PolygonMode, {P{E, "face", D::Face}, P{E, "mode", D::PolygonMode}}),
    fn("glDepthFunc", Fn::DepthFunc, {P{E, "func", D::DepthFunc}}),
    fn("glDepthMask", Fn::DepthMask, {P{Param::Boolean, "flag"}}),
    fn("glClear", Fn::Clear, {P{Param::Bitfield, "mask", D::ClearMask}}, 0, kDraws),
    fn("glClearColor", Fn::ClearColor,
       {P{Param::ClampF, "red"}, P{Param::ClampF, "green"}, P{Param::ClampF, "blue"}, P{Param::ClampF, "alpha"}}),
    fn("glClearDepth", Fn::ClearDepth, {P{Param::ClampD, "depth"}}),
    fn("glViewport", Fn::Viewport,
       {P{I, "x"}, P{I, "y"}, P{Param::Sizei, "width"}, P{Param::Sizei, "height"}}),
    fn("glDepthRange", Fn::DepthRange, {P{Param::ClampD, "near_val"}, P{Param::ClampD, "far_val"}}),
    fn("glPointSize", Fn::PointSize, {P{F, "size"}}),
    fn("glLineWidth", Fn::LineWidth, {P{F, "width"}}),
    // matrices
    fn("glMatrixMode", Fn::MatrixMode, {P{E, "mode", D::MatrixMode}}),
    fn("glLoadIdentity", Fn::LoadIdentity, {}),
    fn("glLoadMatrixf", Fn::LoadMatrixf, {P{Pf, "m"}}, 16),
    fn("glLoadMatrixd", Fn::LoadMatrixd, {P{Pd, "m"}}, 16),
    fn("glMultMatrixf", Fn::MultMatrixf, {P{Pf, "m"}}, 16),
    fn("glMultMatrixd", Fn::MultMatrixd, {P{Pd, "m"}}, 16),
    fn("glPushMatrix", Fn::PushMatrix, {}),
    fn("glPopMatrix", Fn::PopMatrix, {}),
    fn("glRotatef", Fn::Rotatef, {P{F, "angle"}, P{F, "x"}, P{F, "y"}, P{F, "z"}}),
    fn("glRotated", Fn::Rotated, {P{Dbl, "angle"}, P{Dbl, "x"}, P{Dbl, "y"}, P{Dbl, "z"}}),
    fn("glTranslatef", Fn::Translatef, {P{F, "x"}, P{F, "y"}, P{F, "z"}}),
    fn("glTranslated", Fn::Translated, {P{Dbl, "x"}, P{Dbl, "y"}, P{Dbl, "z"}}),
    fn("glScalef", Fn::Scalef, {P{F, "x"}, P{F, "y"}, P{F, "z"}}),
    fn("glScaled", Fn::Scaled, {P{Dbl, "x"}, P{Dbl, "y"}, P{Dbl, "z"}}),
    fn("glFrustum", Fn::Frustum,
       {P{Dbl, "left"}, P{Dbl, "right"}, P{Dbl, "bottom"}, P{Dbl, "top"}, P{Dbl, "near_val"}, P{Dbl, "far_val"}}),
    fn("glOrtho", Fn::Ortho,
       {P{Dbl, "left"}, P{Dbl, "right"}, P{Dbl, "bottom"}, P{Dbl, "top"}, P{Dbl, "near_val"}, P{Dbl, "far_val"}}),
    // immediate mode
    fn("glBegin", Fn::Begin, {P{E, "mode", D::PrimitiveMode}}),
    fn("glEnd", Fn::End, {}),
    fn("glVertex2f", Fn::Vertex2f, {P{F, "x"}, P{F, "y"}}, 0, kDraws),
    fn("glVertex2d", Fn::Vertex2d, {P{Dbl, "x"}, P{Dbl, "y"}}, 0, kDraws),
    fn("glVertex3f", Fn::Vertex3f, {P{F, "x"}, P{F, "y"}, P{F, "z"}}, 0, kDraws),
    fn("glVertex3d", Fn::Vertex3d, {P{Dbl, "x"}, P{Dbl, "y"}, P{Dbl, "z"}}, 0, kDraws),
    fn("glVertex4f", Fn::Vertex4f, {P{F, "x"}, P{F, "y"}, P{F, "z"}, P{F, "w"}}, 0, kDraws),
    fn("glVertex4d", Fn::Vertex4d, {P{Dbl, "x"}, P{Dbl, "y"}, P{Dbl, "z"}, P{Dbl, "w"}}, 0, kDraws),
    fn("glVertex2fv", Fn::Vertex2fv, {P{Pf, "v"}}, 2, kDraws),
    fn("glVertex2dv", Fn::Vertex2dv, {P{Pd, "v"}}, 2, kDraws),
    fn("glVertex3fv", Fn::Vertex3fv, {P{Pf, "v"}}, 3, kDraws),
    fn("glVertex3dv", Fn::Vertex3dv, {P{Pd, "v"}}, 3, kDraws),
    fn("glVertex4fv", Fn::Vertex4fv, {P{Pf, "v"}}, 4, kDraws),
    fn("glVertex4dv", Fn::Vertex4dv, {P{Pd, "v"}}, 4, kDraws),
    fn("glNormal3f", Fn::Normal3f, {P{F, "nx"}, P{F, "ny"}, P{F, "nz"}}),
    fn("glNormal3d", Fn::Normal3d, {P{Dbl, "nx"}, P{Dbl, "ny"}, P{Dbl, "nz"}}),
    fn("glNormal3fv", Fn::Normal3fv, {P{Pf, "v"}}, 3),
    fn("glNormal3dv", Fn::Normal3dv, {P{Pd, "v"}}, 3),
    fn("glColor3f", Fn::Color3f, {P{F, "red"}, P{F, "green"}, P{F, "blue"}}),
    fn("glColor3d", Fn::Color3d, {P{Dbl, "red"}, P{Dbl, "green"}, P{Dbl, "blue"}}),
    fn("glColor3ub", Fn::Color3ub, {P{Ub, "red"}, P{Ub, "green"}, P{Ub, "blue"}}),
    fn("glColor4f", Fn::Color4f, {P{F, "red"}, P{F, "green"}, P{F, "blue"}, P{F, "alpha"}}),
    fn("glColor4d", Fn::Color4d, {P{Dbl, "red"}, P{Dbl, "green"}, P{Dbl, "blue"}, P{Dbl, "alpha"}}),
    fn("glColor4ub", Fn::Color4ub, {P{Ub, "red"}, P{Ub, "green"}, P{Ub, "blue"}, P{Ub, "alpha"}}),
    fn("glColor3fv", Fn::Color3fv, {P{Pf, "v"}}, 3),
    fn("glColor3dv", Fn::Color3dv, {P{Pd, "v"}}, 3),
    fn("glColor3ubv", Fn::Color3ubv, {P{Pub, "v"}}, 3),
    fn("glColor4fv", Fn::Color4fv, {P{Pf, "v"}}, 4),
    fn("glColor4dv", Fn::Color4dv, {P{Pd, "v"}}, 4),
    fn("glColor4ubv", Fn::Color4ubv, {P{Pub, "v"}}, 4),
    // vertex arrays
    fn("glVertexPointer", Fn::VertexPointer,
       {P{I, "size", D::VertexSize}, P{E, "type", D::VertexType}, P{Param::Sizei, "stride", D::Stride}, P{Pv, "ptr"}}),
    fn("glNormalPointer", Fn::NormalPointer,
       {P{E, "type", D::NormalType}, P{Param::Sizei, "stride", D::Stride}, P{Pv, "ptr"}}),
    fn("glColorPointer", Fn::ColorPointer,
       {P{I, "size", D::ColorSize}, P{E, "type", D::ColorType}, P{Param::Sizei, "stride", D::Stride}, P{Pv, "ptr"}}),
    fn("glEnableClientState", Fn::EnableClientState, {P{E, "cap", D::ClientState}}),
    fn("glDisableClientState", Fn::DisableClientState, {P{E, "cap", D::ClientState}}),
    fn("glDrawArrays", Fn::DrawArrays, {P{E, "mode", D::PrimitiveMode}, P{I, "first"}, P{Param::Sizei, "count"}}, 0,
       kDraws),
    fn("glDrawElements", Fn::DrawElements,
       {P{E, "mode", D::PrimitiveMode}, P{Param::Sizei, "count"}, P{E, "type", D::IndexType}, P{Pv, "indices"}}, 0,
       kDraws),
    fn("glArrayElement", Fn::ArrayElement, {P{I, "i"}}, 0, kDraws),
    // frame ends
    fn("glFlush", Fn::Flush, {}, 0, kEndsFrame),
    fn("glFinish", Fn::Finish, {}, 0, kEndsFrame),
    // GLUT
    fn("glutInitWindowSize", Fn::glutInitWindowSize, {P{Param::CInt, "width"}, P{Param::CInt, "height"}}, 0,
       kGlutInit),
    fn("glutInitDisplayMode", Fn::glutInitDisplayMode, {P{Param::CUInt, "displayMode"}}, 0, kGlutInit),
    fn("glutSwapBuffers", Fn::glutSwapBuffers, {}, 0, kEndsFrame),
    fn("glutSolidSphere", Fn::glutSolidSphere, {P{Param::CDouble, "radius"}, P{I, "slices"}, P{I, "stacks"}}, 0,
       kDraws | kGlutShape),
    fn("glutWireSphere", Fn::glutWireSphere, {P{Param::CDouble, "radius"}, P{I, "slices"}, P{I, "stacks"}}, 0,
       kDraws | kGlutShape),
    fn("glutSolidTorus", Fn::glutSolidTorus,
       {P{Param::CDouble, "innerRadius"}, P{Param::CDouble, "outerRadius"}, P{I, "sides"}, P{I, "rings"}}, 0,
       kDraws | kGlutShape),
    fn("glutWireTorus", Fn::glutWireTorus,
       {P{Param::CDouble, "innerRadius"}, P{Param::CDouble, "outerRadius"}, P{I, "sides"}, P{I, "rings"}}, 0,
       kDraws | kGlutShape),
    fn("glutSolidCube", Fn::glutSolidCube, {P{Param::CDouble, "size"}}, 0, kDraws | kGlutShape),
    fn("glutWireCube", Fn::glutWireCube, {P{Param::CDouble, "size"}}, 0, kDraws | kGlutShape),
    fn("glutSolidCone", Fn::glutSolidCone,
       {P{Param::CDouble, "base"}, P{Param::CDouble, "height"}, P{I, "slices"}, P{I, "stacks"}}, 0,
       kDraws | kGlutShape),
    fn("glutWireCone", Fn::glutWireCone,
       {P{Param::CDouble, "base"}, P{Param::CDouble, "height"}, P{I, "slices"}, P{I, "stacks"}}, 0,
       kDraws | kGlutShape),
    fn("glutSolidTeapot", Fn::glutSolidTeapot, {P{Param::CDouble, "size"}}, 0, kDraws | kGlutShape),
    fn("glutWireTeapot", Fn::glutWireTeapot, {P{Param::CDouble, "size"}}, 0, kDraws | kGlutShape),
};

static_assert(kCalls.size() == static_cast<std::size_t>(Fn::Count_), "one row per Fn");
constexpr bool in_fn_order() {
  for (std::size_t i = 0; i < kCalls.size(); ++i)
    if (kCalls[i].fn != static_cast<Fn>(i)) return false;
  return true;
}
static_assert(in_fn_order(), "kCalls rows must follow the order of enum class Fn");

}  // namespace

std::span<const FnInfo> calls() { return kCalls; }

const FnInfo& call_info(Fn f) { return kCalls[static_cast<std::size_t>(f)]; }

const FnInfo* find_call(std::string_view name) {
  for (const FnInfo& info : kCalls)
    if (info.name == name) return &info;
  return nullptr;
}

}  // namespace fl::scenes::detail

namespace fl::scenes {
std::string_view fn_name(Fn f) {
  if (f >= Fn::Count_) return "?";
  return detail::call_info(f).name;
}
}  // namespace fl::scenes
