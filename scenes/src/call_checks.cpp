#include "call_checks.h"

#include "fixedlight/scenes/glut_shapes.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <tuple>

#include "fixedlight/scenes/parser.h"

namespace fl::scenes::detail {

namespace {

constexpr uint32_t kAmbient = 0x1200, kDiffuse = 0x1201, kSpecular = 0x1202, kPosition = 0x1203,
                   kSpotDirection = 0x1204, kEmission = 0x1600, kShininess = 0x1601,
                   kAmbientAndDiffuse = 0x1602, kColorIndexes = 0x1603, kLightModelAmbient = 0x0B53;
constexpr uint32_t kVertexArray = 0x8074, kNormalArray = 0x8075, kColorArray = 0x8076, kTexCoordArray = 0x8078;
constexpr uint32_t kFogColor = 0x0B66, kTextureEnvColor = 0x2201, kTextureBorderColor = 0x1004,
                   kObjectPlane = 0x2501, kEyePlane = 0x2502;

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llX", static_cast<unsigned long long>(v));
  return buf;
}

// How a message names an enum argument: as written when it was one name, else by its value's name.
std::string enum_spelling(const ArgSite& site, const Classification& c, int64_t value) {
  if (!site.spelled.empty()) return std::string(site.spelled);
  if (!c.name.empty()) return std::string(c.name);
  return hex(static_cast<uint64_t>(value));
}

std::string plural(int64_t n, std::string_view one, std::string_view many) {
  return std::to_string(n) + " " + std::string(n == 1 ? one : many);
}

const ArrayDecl& array_of(const std::vector<ArrayDecl>& arrays, const Arg& a) { return arrays[a.array]; }

}  // namespace

// Values GL reads through the pointer of a vector call: fixed, or by pname (an invalid pname
// reads nothing, GL only records GL_INVALID_ENUM).
int values_read(const FnInfo& info, const Call& call) {
  const auto pname = [&](int i) { return static_cast<uint32_t>(call.args[i].integer); };
  switch (info.fn) {
    case Fn::Materialfv:
    case Fn::Materialiv:
      switch (pname(1)) {
        case kAmbient: case kDiffuse: case kSpecular: case kEmission: case kAmbientAndDiffuse: return 4;
        case kShininess: return 1;
        case kColorIndexes: return 3;
        default: return 0;
      }
    case Fn::Lightfv:
    case Fn::Lightiv:
      switch (pname(1)) {
        case kAmbient: case kDiffuse: case kSpecular: case kPosition: return 4;
        case kSpotDirection: return 3;
        default: return classify(Domain::LightPname, pname(1)).support == Support::Modelled ? 1 : 0;
      }
    case Fn::LightModelfv:
    case Fn::LightModeliv:
      if (pname(0) == kLightModelAmbient) return 4;
      return classify(Domain::LightModelPname, pname(0)).support == Support::Modelled ? 1 : 0;
    // The accepted vector calls: Mesa reads one value for any other pname, valid or not.
    case Fn::Fogfv: case Fn::Fogiv: return pname(0) == kFogColor ? 4 : 1;
    case Fn::TexEnvfv: case Fn::TexEnviv: return pname(1) == kTextureEnvColor ? 4 : 1;
    case Fn::TexParameterfv: case Fn::TexParameteriv: return pname(1) == kTextureBorderColor ? 4 : 1;
    case Fn::TexGeniv: case Fn::TexGenfv: case Fn::TexGendv:
      return pname(1) == kObjectPlane || pname(1) == kEyePlane ? 4 : 1;
    case Fn::DeleteTextures: return call.args[0].integer > 0 ? static_cast<int>(std::min<int64_t>(call.args[0].integer, 1 << 30)) : 0;
    default: return info.reads;
  }
}

// A pixel format's components and a pixel type's bytes per component (or per pixel, packed),
// for the sizes glTexImage reads; nullopt for anything else (a GL error that reads nothing).
static std::optional<int> format_components(int64_t format) {
  switch (format) {
    case 0x1900: case 0x1901: case 0x1902: case 0x1903: case 0x1904: case 0x1905: case 0x1906: case 0x1909:
      return 1;  // COLOR_INDEX, STENCIL_INDEX, DEPTH_COMPONENT, RED, GREEN, BLUE, ALPHA, LUMINANCE
    case 0x190A: case 0x8227: return 2;  // LUMINANCE_ALPHA, RG
    case 0x1907: case 0x80E0: return 3;  // RGB, BGR
    case 0x1908: case 0x80E1: return 4;  // RGBA, BGRA
    default: return std::nullopt;
  }
}
struct PixelType {
  int bytes = 0;        // per component, or per pixel when packed
  bool packed = false;
  ElementType element = ElementType::UByte;
};
static std::optional<PixelType> pixel_type(int64_t type) {
  switch (type) {
    case 0x1400: return PixelType{1, false, ElementType::Byte};
    case 0x1401: return PixelType{1, false, ElementType::UByte};
    case 0x1402: return PixelType{2, false, ElementType::Short};
    case 0x1403: return PixelType{2, false, ElementType::UShort};
    case 0x1404: return PixelType{4, false, ElementType::Int};
    case 0x1405: return PixelType{4, false, ElementType::UInt};
    case 0x1406: return PixelType{4, false, ElementType::Float};
    case 0x8032: case 0x8362: return PixelType{1, true, ElementType::UByte};   // 3_3_2 and its _REV
    case 0x8033: case 0x8034: case 0x8363: case 0x8364: case 0x8365: case 0x8366:
      return PixelType{2, true, ElementType::UShort};                            // 4_4_4_4, 5_5_5_1, 5_6_5, ...
    case 0x8035: case 0x8036: case 0x8367: case 0x8368:
      return PixelType{4, true, ElementType::UInt};                              // 8_8_8_8, 10_10_10_2, ...
    default: return std::nullopt;
  }
}


void UnpackState::apply(int64_t pname, int64_t v) {
  switch (pname) {
    case 0x0CF5: if (v == 1 || v == 2 || v == 4 || v == 8) alignment = v; break;  // GL_UNPACK_ALIGNMENT
    case 0x0CF2: if (v >= 0) row_length = v; break;                              // GL_UNPACK_ROW_LENGTH
    case 0x0CF3: if (v >= 0) skip_rows = v; break;                               // GL_UNPACK_SKIP_ROWS
    case 0x0CF4: if (v >= 0) skip_pixels = v; break;                             // GL_UNPACK_SKIP_PIXELS
    default: break;
  }
}

// glTexImage1D/2D read width x height pixels laid out as GL_UNPACK_* says (GL 2.1 section 3.6.4).
std::optional<ImageRead> image_read(const Call& call, const UnpackState& unpack) {
  const bool two_d = call.fn == Fn::TexImage2D;
  const int64_t width = call.args[3].integer, height = two_d ? call.args[4].integer : 1;
  const std::size_t format_arg = two_d ? 6 : 5, type_arg = format_arg + 1;
  const auto components = format_components(call.args[format_arg].integer);
  const auto type = pixel_type(call.args[type_arg].integer);
  if (!components || !type || width <= 0 || height <= 0 || width > (1 << 16) || height > (1 << 16))
    return std::nullopt;  // a GL error: nothing is read
  const int64_t per_pixel = type->packed ? type->bytes : int64_t{*components} * type->bytes;
  const int64_t row_pixels = unpack.row_length > 0 ? unpack.row_length : width;
  int64_t row_bytes = row_pixels * per_pixel;
  const int64_t align = unpack.alignment;
  if (type->bytes < align) row_bytes = (row_bytes + align - 1) / align * align;
  const int64_t bytes = (unpack.skip_rows + height - 1) * row_bytes + (unpack.skip_pixels + width) * per_pixel;
  const auto es = static_cast<int64_t>(element_size(type->element));
  return ImageRead{static_cast<std::size_t>((bytes + es - 1) / es), type->element, format_arg, type_arg};
}

std::optional<ElementType> element_type_of_gl_type(int64_t gl_type) {
  switch (gl_type) {
    case 0x1400: return ElementType::Byte;
    case 0x1401: return ElementType::UByte;
    case 0x1402: return ElementType::Short;
    case 0x1403: return ElementType::UShort;
    case 0x1404: return ElementType::Int;
    case 0x1405: return ElementType::UInt;
    case 0x1406: return ElementType::Float;
    case 0x140A: return ElementType::Double;
    default: return std::nullopt;
  }
}

std::string describe_array(const ArrayDecl& a) {
  return "array '" + a.name + "' (" + std::string(element_type_name(a.type)) + "[" + std::to_string(a.count) + "])";
}

void CallChecker::check(const FnInfo& info, const Call& call, std::span<const ArgSite> sites) {
  check_not_modelled(info, call, sites);
  check_pointer_types(info, call, sites);
  check_read_length(info, call, sites);
  if (const uint64_t vertices = glut_shape_vertices(call); vertices > kMaxShapeVertices)
    throw ParseError(call.where, std::string(info.name) + " would make " + std::to_string(vertices) +
                                     " vertices; a GLUT shape may have at most " + std::to_string(kMaxShapeVertices) +
                                     " (its slices, stacks, sides or rings are too many)");
  if (info.fn == Fn::TexImage1D || info.fn == Fn::TexImage2D) check_image(info, call, sites);
  track_state(info, call);
}

void CallChecker::check_image(const FnInfo& info, const Call& call, std::span<const ArgSite> sites) const {
  if (in_begin_) return;  // a GL error: nothing is read
  const auto read = image_read(call, unpack_);
  if (!read) return;
  const std::size_t ptr = read->type_arg + 1;
  const ArrayDecl& a = array_of(arrays_, call.args[ptr]);
  if (a.type != read->element)
    throw ParseError(sites[ptr].where, std::string(info.name) + " type " +
                                           enum_spelling(sites[read->type_arg], Classification{},
                                                         call.args[read->type_arg].integer) +
                                           " needs a " + std::string(element_type_name(read->element)) + " array, but '" +
                                           a.name + "' is " + std::string(element_type_name(a.type)) + "[" +
                                           std::to_string(a.count) + "]");
  const std::size_t available = a.count - call.args[ptr].offset;
  if (read->values <= available) return;
  const bool two_d = info.fn == Fn::TexImage2D;
  std::string what = std::string(info.name) + "(" + std::to_string(call.args[3].integer) +
                     (two_d ? "x" + std::to_string(call.args[4].integer) : "") + " " +
                     enum_spelling(sites[read->format_arg], Classification{}, call.args[read->format_arg].integer) + " " +
                     enum_spelling(sites[read->type_arg], Classification{}, call.args[read->type_arg].integer) + ")";
  throw ParseError(sites[ptr].where, what + " reads " + plural(static_cast<int64_t>(read->values), "value", "values") +
                                         ", but " + describe_array(a) + " has only " + std::to_string(available));
}

void CallChecker::check_not_modelled(const FnInfo& info, const Call& call, std::span<const ArgSite> sites) const {
  for (std::size_t i = 0; i < info.argc; ++i) {
    const ParamInfo& p = info.params[i];
    if (p.domain == Domain::None || is_pointer(p.type)) continue;
    const int64_t value = call.args[i].integer;
    const Classification c = classify(p.domain, value);
    if (c.support != Support::NotModelled) continue;
    std::string what;
    if (p.domain == Domain::Stride) what = "stride " + std::to_string(value);
    else if (p.domain == Domain::ClearMask) what = std::string(c.name);  // the offending bit, not the whole mask
    else what = enum_spelling(sites[i], c, value);
    std::string message = std::string(info.name) + ": " + what + " is not modelled by fixedlight";
    if (!c.note.empty()) message += " (" + std::string(c.note) + ")";
    throw ParseError(sites[i].where, message);
  }
}

void CallChecker::check_pointer_types(const FnInfo& info, const Call& call, std::span<const ArgSite> sites) const {
  for (std::size_t i = 0; i < info.argc; ++i) {
    const ParamInfo& p = info.params[i];
    if (!is_pointer(p.type)) continue;
    const ArrayDecl& a = array_of(arrays_, call.args[i]);
    if (const auto need = pointee(p.type)) {
      if (a.type != *need)
        throw ParseError(sites[i].where, std::string(info.name) + " argument " + std::to_string(i + 1) + " (" +
                                             std::string(param_spelling(p.type)) + std::string(p.name) + ") needs a " +
                                             std::string(element_type_name(*need)) + " array, but '" + a.name +
                                             "' is " + std::string(element_type_name(a.type)) + "[" +
                                             std::to_string(a.count) + "]");
      continue;
    }
    // const GLvoid *: the element type must be the one the call's type enum names. An invalid type
    // enum is a GL error that reads nothing, so there is nothing to agree with.
    std::size_t type_arg = 0;
    switch (info.fn) {
      case Fn::VertexPointer: case Fn::ColorPointer: case Fn::TexCoordPointer: type_arg = 1; break;
      case Fn::NormalPointer: type_arg = 0; break;
      case Fn::DrawElements: type_arg = 2; break;
      default: continue;
    }
    const int64_t gl_type = call.args[type_arg].integer;
    const Classification c = classify(info.params[type_arg].domain, gl_type);
    if (!usable(c.support)) continue;
    const ElementType need = *element_type_of_gl_type(gl_type);
    if (a.type != need)
      throw ParseError(sites[i].where, std::string(info.name) + " type " + enum_spelling(sites[type_arg], c, gl_type) +
                                           " needs a " + std::string(element_type_name(need)) + " array, but '" +
                                           a.name + "' is " + std::string(element_type_name(a.type)) + "[" +
                                           std::to_string(a.count) + "]");
  }
}

void CallChecker::check_read_length(const FnInfo& info, const Call& call, std::span<const ArgSite> sites) const {
  const int n = values_read(info, call);
  if (n == 0) return;
  std::size_t ptr = 0;
  while (!is_pointer(info.params[ptr].type)) ++ptr;
  const Arg& arg = call.args[ptr];
  const ArrayDecl& a = array_of(arrays_, arg);
  const std::size_t available = a.count - arg.offset;
  if (available >= static_cast<std::size_t>(n)) return;
  std::string what(info.name);
  if (info.fn != Fn::LoadMatrixf && info.fn != Fn::LoadMatrixd && info.fn != Fn::MultMatrixf &&
      info.fn != Fn::MultMatrixd && info.reads == 0) {
    const std::size_t pname = ptr - 1;
    what += "(" + enum_spelling(sites[pname], classify(info.params[pname].domain, call.args[pname].integer),
                                call.args[pname].integer) + ")";
  }
  std::string message = what + " reads " + plural(n, "value", "values") + ", but " + describe_array(a) + " has only " +
                        std::to_string(available);
  if (arg.offset > 0) message += " from element " + std::to_string(arg.offset);
  throw ParseError(sites[ptr].where, message);
}

CallChecker::Binding* CallChecker::binding_for(int64_t client_state) {
  switch (client_state) {
    case kVertexArray: return &vertex_;
    case kNormalArray: return &normal_;
    case kColorArray: return &color_;
    case kTexCoordArray: return &texcoord_;
    default: return nullptr;
  }
}

void CallChecker::track_state(const FnInfo& info, const Call& call) {
  const auto arg = [&](int i) { return call.args[i].integer; };
  const auto modelled = [&](int i) { return usable(classify(info.params[i].domain, arg(i)).support); };
  const auto bind = [&](Binding& b, int size, int type_arg, int stride_arg, int ptr_arg) {
    // Inside glBegin/glEnd, or with an invalid size, type or stride, GL records an error and keeps
    // the old pointer.
    if (in_begin_ || !modelled(type_arg) || arg(stride_arg) < 0) return;
    if (info.fn != Fn::NormalPointer && !modelled(0)) return;
    const Arg& p = call.args[ptr_arg];
    const std::size_t es = element_size(arrays_[p.array].type);
    b.source = Binding::Source::User;
    b.array = p.array;
    b.offset_bytes = uint64_t{p.offset} * es;
    b.size = size;
    b.stride = arg(stride_arg) != 0 ? static_cast<uint64_t>(arg(stride_arg)) : uint64_t(size) * es;
    b.where = call.where;
  };

  switch (info.fn) {
    case Fn::Begin:
      if (!in_begin_ && modelled(0)) in_begin_ = true;
      break;
    case Fn::End: in_begin_ = false; break;
    case Fn::VertexPointer: bind(vertex_, static_cast<int>(arg(0)), 1, 2, 3); break;
    case Fn::NormalPointer: bind(normal_, 3, 0, 1, 2); break;
    case Fn::ColorPointer: bind(color_, static_cast<int>(arg(0)), 1, 2, 3); break;
    case Fn::TexCoordPointer: bind(texcoord_, static_cast<int>(arg(0)), 1, 2, 3); break;
    case Fn::PixelStorei:
    case Fn::PixelStoref: {
      if (in_begin_) break;
      unpack_.apply(arg(0), info.fn == Fn::PixelStorei ? arg(1) : static_cast<int64_t>(call.args[1].real));
      break;
    }
    case Fn::EnableClientState:
    case Fn::DisableClientState:
      if (!in_begin_)
        if (Binding* b = binding_for(arg(0))) b->enabled = info.fn == Fn::EnableClientState;
      break;
    case Fn::DrawArrays:
      // A GL error (inside glBegin, negative count, bad mode) draws and reads nothing.
      if (in_begin_ || arg(2) <= 0 || !modelled(0)) break;
      check_reads(info, call, arg(1), arg(1) + arg(2) - 1);
      break;
    case Fn::DrawElements: {
      if (in_begin_ || arg(1) <= 0 || !modelled(0) || !modelled(2)) break;
      const Arg& p = call.args[3];
      const ArrayDecl& indices = arrays_[p.array];
      const auto count = static_cast<std::size_t>(arg(1));
      if (indices.count - p.offset < count) {
        std::string message = "glDrawElements reads " + plural(arg(1), "index", "indices") + ", but " +
                              describe_array(indices) + " has only " + std::to_string(indices.count - p.offset);
        if (p.offset > 0) message += " from element " + std::to_string(p.offset);
        throw ParseError(call.where, message);
      }
      int64_t lo = std::numeric_limits<int64_t>::max(), hi = 0;
      for (std::size_t k = 0; k < count; ++k) {
        const auto index = static_cast<int64_t>(indices.value(p.offset + k));
        lo = std::min(lo, index);
        hi = std::max(hi, index);
      }
      check_reads(info, call, lo, hi);
      break;
    }
    case Fn::ArrayElement: check_reads(info, call, arg(0), arg(0)); break;
    default:
      if ((info.flags & kGlutShape) && !in_begin_) {
        // freeglut enables GL_VERTEX_ARRAY and GL_NORMAL_ARRAY, points them at its own arrays, draws,
        // and disables them again; an enabled colour array would be read for GLUT's vertices.
        const bool teapot = info.fn == Fn::glutSolidTeapot || info.fn == Fn::glutWireTeapot;
        for (auto [b, name, what] : {std::tuple{&color_, "GL_COLOR_ARRAY", "colours"},
                                     std::tuple{&texcoord_, "GL_TEXTURE_COORD_ARRAY", "texture coordinates"}}) {
          if (!b->enabled || (teapot && b == &texcoord_)) continue;  // the teapot binds its own
          std::string message = std::string(info.name) + " with " + name + " enabled would read " + what;
          if (b->source == Binding::Source::User) message += " from array '" + arrays_[b->array].name + "'";
          message += " for GLUT's own vertices; disable " + std::string(name) + " before drawing a GLUT shape";
          throw ParseError(call.where, message);
        }
        // The teapot enables GL_TEXTURE_COORD_ARRAY for its own coordinates and disables it after.
        if (teapot) texcoord_ = Binding{};
        for (Binding* b : {&vertex_, &normal_}) {
          *b = Binding{};
          b->source = Binding::Source::Glut;
          b->shape = info.fn;
          b->where = call.where;
        }
      }
      break;
  }
}

void CallChecker::check_reads(const FnInfo& info, const Call& call, int64_t first, int64_t last) const {
  check_binding(info, call, vertex_, "GL_VERTEX_ARRAY", "glVertexPointer", first, last);
  check_binding(info, call, normal_, "GL_NORMAL_ARRAY", "glNormalPointer", first, last);
  check_binding(info, call, color_, "GL_COLOR_ARRAY", "glColorPointer", first, last);
  check_binding(info, call, texcoord_, "GL_TEXTURE_COORD_ARRAY", "glTexCoordPointer", first, last);
}

void CallChecker::check_binding(const FnInfo& info, const Call& call, const Binding& b, std::string_view array_name,
                                std::string_view pointer_call, int64_t first, int64_t last) const {
  if (!b.enabled) return;
  const std::string reads = std::string(info.name) + " reads " + std::string(array_name);
  if (b.source == Binding::Source::None)
    throw ParseError(call.where, reads + ", but no " + std::string(pointer_call) +
                                     " has set it (GL would read through a null pointer)");
  if (b.source == Binding::Source::Glut)
    throw ParseError(call.where, reads + ", which still points to the arrays of " + std::string(fn_name(b.shape)) +
                                     " at " + b.where.str() + " (GLUT's own memory); call " +
                                     std::string(pointer_call) + " first");
  const ArrayDecl& a = arrays_[b.array];
  const long double bytes = static_cast<long double>(a.count * element_size(a.type));
  const long double element_bytes = static_cast<long double>(b.size) * static_cast<long double>(element_size(a.type));
  const auto start = [&](int64_t i) {
    return static_cast<long double>(b.offset_bytes) + static_cast<long double>(i) * static_cast<long double>(b.stride);
  };
  if (start(first) >= 0 && start(last) + element_bytes <= bytes) return;
  // Whole elements the binding can reach from element 0.
  const long double room = bytes - static_cast<long double>(b.offset_bytes) - element_bytes;
  const auto holds = room < 0 ? int64_t{0} : static_cast<int64_t>(room / static_cast<long double>(b.stride)) + 1;
  std::string message = reads + (first == last ? " element " + std::to_string(first)
                                               : " elements " + std::to_string(first) + " to " + std::to_string(last));
  message += ", but " + describe_array(a) + " bound by " + std::string(pointer_call) + " at " + b.where.str() +
             " (size " + std::to_string(b.size) + ", stride " + std::to_string(b.stride) + " bytes";
  if (b.offset_bytes > 0) message += ", from element " + std::to_string(b.offset_bytes / element_size(a.type));
  message += ") holds " + plural(holds, "element", "elements");
  throw ParseError(call.where, message);
}

}  // namespace fl::scenes::detail
