#include "fixedlight/scenes/scene.h"

#include <cstring>

#include "fixedlight/scenes/parser.h"

namespace fl::scenes {

std::string SourceLocation::str() const {
  std::string out = file ? *file : std::string("<scene>");
  if (line == 0) return out;  // the file as a whole (unreadable, too large)
  out += ":" + std::to_string(line);
  if (column != 0) out += ":" + std::to_string(column);
  return out;
}

std::size_t element_size(ElementType t) {
  switch (t) {
    case ElementType::Byte:
    case ElementType::UByte: return 1;
    case ElementType::Short:
    case ElementType::UShort: return 2;
    case ElementType::Int:
    case ElementType::UInt:
    case ElementType::Float: return 4;
    case ElementType::Double: return 8;
  }
  return 0;
}

std::string_view element_type_name(ElementType t) {
  switch (t) {
    case ElementType::Byte: return "GLbyte";
    case ElementType::UByte: return "GLubyte";
    case ElementType::Short: return "GLshort";
    case ElementType::UShort: return "GLushort";
    case ElementType::Int: return "GLint";
    case ElementType::UInt: return "GLuint";
    case ElementType::Float: return "GLfloat";
    case ElementType::Double: return "GLdouble";
  }
  return "?";
}

namespace {
template <class T>
double load(const std::vector<std::byte>& storage, std::size_t i) {
  T v;
  std::memcpy(&v, storage.data() + i * sizeof(T), sizeof(T));
  return static_cast<double>(v);
}
}  // namespace

double ArrayDecl::value(std::size_t i) const {
  switch (type) {
    case ElementType::Byte: return load<int8_t>(storage, i);
    case ElementType::UByte: return load<uint8_t>(storage, i);
    case ElementType::Short: return load<int16_t>(storage, i);
    case ElementType::UShort: return load<uint16_t>(storage, i);
    case ElementType::Int: return load<int32_t>(storage, i);
    case ElementType::UInt: return load<uint32_t>(storage, i);
    case ElementType::Float: return load<float>(storage, i);
    case ElementType::Double: return load<double>(storage, i);
  }
  return 0.0;
}

const void* Arg::pointer(const std::vector<ArrayDecl>& arrays) const {
  const ArrayDecl& a = arrays[array];
  return static_cast<const std::byte*>(a.data()) + std::size_t{offset} * element_size(a.type);
}

ParseError::ParseError(SourceLocation where, std::string message)
    : std::runtime_error(where.str() + ": error: " + message), where_(std::move(where)), message_(std::move(message)) {}

}  // namespace fl::scenes
