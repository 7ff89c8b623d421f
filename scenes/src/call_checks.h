// What the parser checks beyond syntax and C typing, replaying GL's own state where it matters:
// enum values fixedlight does not model, pointer element types, arrays long enough for what GL
// reads, and glBegin/glEnd plus client-array state so that draw calls never read outside arrays.
// Calls GL would reject with a GL error pass (they are recorded), but change no tracked state.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "call_table.h"
#include "fixedlight/scenes/scene.h"

namespace fl::scenes::detail {

// Where an argument was written, and its spelling when it is a single identifier (GL_POSITION).
struct ArgSite {
  SourceLocation where;
  std::string_view spelled;
};

// glPixelStore's GL_UNPACK_* state, for the sizes glTexImage reads.
struct UnpackState {
  int64_t alignment = 4, row_length = 0, skip_rows = 0, skip_pixels = 0;
  void apply(int64_t pname, int64_t value);  // glPixelStore (other pnames change nothing here)
};

// What a glTexImage1D/2D call reads through its pixel pointer; nullopt when GL rejects it.
struct ImageRead {
  std::size_t values = 0;     // elements of `element`
  ElementType element = ElementType::UByte;
  std::size_t format_arg = 0, type_arg = 0;
};
std::optional<ImageRead> image_read(const Call& call, const UnpackState& unpack);

// Values GL reads through the pointer of a vector call: fixed, or by pname (an invalid pname
// reads nothing for the modelled calls, GL only records GL_INVALID_ENUM). glTexImage: image_read.
int values_read(const FnInfo& info, const Call& call);

class CallChecker {
 public:
  explicit CallChecker(const std::vector<ArrayDecl>& arrays) : arrays_(arrays) {}

  // Throws ParseError at the offending argument, or at the call for draws reading out of bounds.
  void check(const FnInfo& info, const Call& call, std::span<const ArgSite> sites);

 private:
  struct Binding {
    enum class Source : uint8_t { None, User, Glut };
    Source source = Source::None;
    bool enabled = false;
    uint32_t array = 0;
    uint64_t offset_bytes = 0;
    int size = 0;
    uint64_t stride = 0;  // effective: the element size when the call passed 0
    SourceLocation where;  // the gl*Pointer call, or the GLUT shape that bound its own arrays
    Fn shape = Fn::Count_;
  };

  void check_not_modelled(const FnInfo& info, const Call& call, std::span<const ArgSite> sites) const;
  void check_pointer_types(const FnInfo& info, const Call& call, std::span<const ArgSite> sites) const;
  void check_read_length(const FnInfo& info, const Call& call, std::span<const ArgSite> sites) const;
  void check_image(const FnInfo& info, const Call& call, std::span<const ArgSite> sites) const;
  void track_state(const FnInfo& info, const Call& call);
  void check_reads(const FnInfo& info, const Call& call, int64_t first, int64_t last) const;
  void check_binding(const FnInfo& info, const Call& call, const Binding& b, std::string_view array_name,
                     std::string_view pointer_call, int64_t first, int64_t last) const;
  Binding* binding_for(int64_t client_state);

  const std::vector<ArrayDecl>& arrays_;
  bool in_begin_ = false;
  Binding vertex_, normal_, color_, texcoord_;
  UnpackState unpack_;
};

// The element type GL reads for a GL type enum (GL_FLOAT → Float), if it is one.
std::optional<ElementType> element_type_of_gl_type(int64_t gl_type);

// "array 'pos' (GLfloat[3])"
std::string describe_array(const ArrayDecl& a);

}  // namespace fl::scenes::detail
