// ProgramStream: a program's GL calls in, a scene file out (program_stream.h).
//
// Two layers. The program layer keeps what a running program's GL holds and a scene file cannot:
// client-array pointers into the program's memory, display lists, glPixelStore's unpack state;
// it turns every call into a command whose data is owned (arrays copied when GL reads them). The
// scene layer writes those commands as scene statements: it declares arrays (once per distinct
// content), sets the scene's own client arrays before each array draw, buffers glBegin/glEnd
// blocks (glArrayElement needs the arrays set before glBegin), and counts frames.
#include "fixedlight/scenes/program_stream.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <unordered_map>

#include "call_checks.h"
#include "call_table.h"
#include "enum_domains.h"
#include "gl_names.h"
#include "parse_limits.h"

namespace fl::scenes {

namespace {

using detail::call_info;
using detail::Domain;
using detail::FnInfo;
using detail::Param;

constexpr uint32_t kVertexArray = 0x8074, kNormalArray = 0x8075, kColorArray = 0x8076, kTexCoordArray = 0x8078;
constexpr uint32_t kCompileAndExecute = 0x1301;
constexpr int kMaxListNesting = 64;  // GL_MAX_LIST_NESTING in Mesa

// The four client arrays, in the order the scene's set-up calls are written.
enum ArrayKind : uint8_t { kVertex, kNormal, kColor, kTexCoord, kArrayKinds };
constexpr Fn kPointerFn[kArrayKinds] = {Fn::VertexPointer, Fn::NormalPointer, Fn::ColorPointer, Fn::TexCoordPointer};
constexpr uint32_t kClientState[kArrayKinds] = {kVertexArray, kNormalArray, kColorArray, kTexCoordArray};
constexpr const char* kArrayRole[kArrayKinds] = {"vertices", "normals", "colors", "texcoords"};

std::optional<ArrayKind> array_kind(int64_t client_state) {
  for (int k = 0; k < kArrayKinds; ++k)
    if (client_state == kClientState[k]) return static_cast<ArrayKind>(k);
  return std::nullopt;
}

std::optional<ElementType> gl_element_type(int64_t gl_type) { return detail::element_type_of_gl_type(gl_type); }

// Data the stream owns: `count` elements of `type`.
struct OwnedArray {
  ElementType type = ElementType::Float;
  std::vector<std::byte> bytes;
  std::size_t count() const { return bytes.size() / element_size(type); }
};

struct OwnedArg {
  int64_t integer = 0;
  double real = 0.0;
  std::optional<OwnedArray> array;
};
OwnedArg owned(int64_t v) {
  OwnedArg a;
  a.integer = v;
  return a;
}

// A client array as a draw read it: the elements [0, max index], de-interleaved.
struct ArraySnapshot {
  bool enabled = false;
  int size = 0;
  int64_t gl_type = 0;
  OwnedArray data;
};

// One command in execution order, with its data owned. Display lists hold these.
struct Command {
  enum class Kind : uint8_t { Call, ArrayDraw, ArrayElement, CallList } kind = Kind::Call;
  Fn fn = Fn::Count_;
  std::vector<OwnedArg> args;
  ArraySnapshot arrays[kArrayKinds];  // ArrayDraw: the arrays read; ArrayElement: one element each
  int64_t element = 0;                // ArrayElement: its index
  uint32_t list = 0;                  // CallList
};

// ---- number and name formatting ----

void finite_or_throw(double v, const char* what) {
  if (!std::isfinite(v))
    throw StreamError(std::string("the program passed ") + (std::isnan(v) ? "NaN" : "an infinite value") + " to " +
                      what + ", which a scene file cannot hold");
}

// The shortest decimal that reads back as exactly this float (written with an f suffix) or double.
std::string float_literal(float v, const char* what) {
  finite_or_throw(v, what);
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + "f";
}
std::string double_literal(double v, const char* what) {
  finite_or_throw(v, what);
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llX", static_cast<unsigned long long>(v));
  return buf;
}

// A name for an enum value with no domain: the core GL_ name (no vendor suffix), shortest first.
const std::unordered_map<uint64_t, std::string_view>& gl_enum_names() {
  static const auto table = [] {
    std::unordered_map<uint64_t, std::string_view> t;
    const auto vendor = [](std::string_view n) {
      const auto u = n.rfind('_');
      const std::string_view suffix = u == std::string_view::npos ? "" : n.substr(u + 1);
      for (std::string_view v : {"EXT", "ARB", "NV", "ATI", "SGIS", "SGIX", "IBM", "MESA", "APPLE", "KHR", "OES",
                                 "AMD", "INTEL", "SUN", "HP", "SGI", "3DFX", "NVX", "OML", "PGI", "REND", "S3", "WIN"})
        if (suffix == v) return true;
      return false;
    };
    for (const detail::HeaderMacro& m : detail::header_macros()) {
      if (!m.name.starts_with("GL_") || m.value.empty() || m.value.starts_with('-')) continue;
      uint64_t v = 0;
      const std::string_view digits = m.value.starts_with("0x") || m.value.starts_with("0X") ? m.value.substr(2) : m.value;
      const int base = digits.size() != m.value.size() ? 16 : 10;
      auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v, base);
      if (ec != std::errc{} || p != digits.data() + digits.size() || v < 0x100 || v > 0xFFFFFFFFu) continue;
      auto it = t.find(v);
      const bool better = it == t.end() || (vendor(it->second) && !vendor(m.name)) ||
                          (vendor(it->second) == vendor(m.name) &&
                           (m.name.size() < it->second.size() ||
                            (m.name.size() == it->second.size() && m.name < it->second)));
      if (better) t[v] = m.name;
    }
    return t;
  }();
  return table;
}

std::string enum_literal(Domain domain, int64_t value) {
  if (domain != Domain::None) {
    const detail::Classification c = detail::classify(domain, value);
    if (!c.name.empty()) return std::string(c.name);
  } else if (value >= 0x100) {
    const auto& names = gl_enum_names();
    if (auto it = names.find(static_cast<uint64_t>(value)); it != names.end()) return std::string(it->second);
  }
  return value >= 0 && value < 0x100 ? std::to_string(value) : hex(static_cast<uint64_t>(value));
}

std::string clear_mask_literal(int64_t mask) {
  static constexpr std::pair<uint32_t, const char*> kBits[] = {{0x4000, "GL_COLOR_BUFFER_BIT"},
                                                               {0x0100, "GL_DEPTH_BUFFER_BIT"},
                                                               {0x0400, "GL_STENCIL_BUFFER_BIT"},
                                                               {0x0200, "GL_ACCUM_BUFFER_BIT"}};
  auto bits = static_cast<uint64_t>(mask);
  std::string out;
  for (auto [bit, name] : kBits)
    if (bits & bit) {
      out += (out.empty() ? "" : " | ") + std::string(name);
      bits &= ~uint64_t{bit};
    }
  if (bits || out.empty()) out += (out.empty() ? "" : " | ") + hex(bits);
  return out;
}

std::string display_mode_literal(uint32_t mode) {
  static constexpr std::pair<uint32_t, const char*> kBits[] = {
      {0x0002, "GLUT_DOUBLE"}, {0x0010, "GLUT_DEPTH"},        {0x0008, "GLUT_ALPHA"},  {0x0020, "GLUT_STENCIL"},
      {0x0004, "GLUT_ACCUM"},  {0x0080, "GLUT_MULTISAMPLE"}, {0x0100, "GLUT_STEREO"}, {0x0001, "GLUT_INDEX"},
      {0x0200, "GLUT_LUMINANCE"}};
  std::string out = mode & 0x0001 ? "" : "GLUT_RGBA";
  uint32_t rest = mode;
  for (auto [bit, name] : kBits)
    if (rest & bit) {
      out += (out.empty() ? "" : " | ") + std::string(name);
      rest &= ~bit;
    }
  if (!(mode & 0x0002)) out += " | GLUT_SINGLE";
  if (rest) out += " | " + hex(rest);
  return out;
}

}  // namespace

// ---------------------------------------------------------------- the scene layer

struct ProgramStream::Impl {
  StreamOptions options;
  int width = 300, height = 300;
  uint32_t display_mode = 0;
  bool window_written = false;

  // ---- program layer state
  struct ClientArray {
    bool enabled = false;
    int size = 4;
    int64_t gl_type = 0x1406;
    int64_t stride = 0;
    Memory memory;
    bool bound = false;  // a gl*Pointer call has set it
  };
  ClientArray client[kArrayKinds];
  detail::UnpackState unpack;
  std::map<uint32_t, std::vector<Command>> lists;
  struct Compiling {
    uint32_t list = 0;
    bool execute = false;
    std::vector<Command> commands;
  };
  std::optional<Compiling> compiling;
  uint32_t list_base = 0;
  int nesting = 0;
  bool program_in_begin = false;  // the program's glBegin/glEnd, for the client-state calls' errors

  // ---- scene layer state
  enum class StmtKind : uint8_t { Declaration, State, Draw, BlockBegin, BlockVertex, BlockAttribute, BlockEnd, FrameEnd, Comment };
  struct Stmt {
    std::string text;
    StmtKind kind;
    int frame;
    bool first_teapot = false;
  };
  std::vector<Stmt> stmts;
  std::size_t bytes = 0;
  std::unordered_map<std::string, std::string> declared;  // type byte + content -> name
  std::map<std::string, int> role_counts;
  struct SceneArray {
    bool enabled = false;
    bool known = true;     // false after a pointer call the scene could not mirror exactly
    std::string name;
    int size = 0;
    int64_t gl_type = 0;
  };
  SceneArray scene_client[kArrayKinds];
  std::vector<Command> block;  // a glBegin/glEnd block being gathered
  bool in_block = false;
  // Frames, as the scene language counts them.
  int frame = 0;               // the frame the next statement belongs to
  bool last_was_flush = false; // the previous statement was a glFlush/glFinish frame end
  bool frame_comment_due = true;
  bool teapot_seen[2] = {false, false};
  bool stopped = false;        // past the last kept frame

  // ----------------------------------------------------------- output

  void add(std::string text, StmtKind kind, bool first_teapot = false) {
    bytes += text.size() + 1;
    if (bytes > options.max_bytes)
      throw StreamError("the scene would be larger than the scene file limit of " +
                        std::to_string(options.max_bytes >> 20) + " MiB");
    stmts.push_back({std::move(text), kind, frame, first_teapot});
  }

  std::string declare(const char* role, const OwnedArray& a) {
    std::string key(1, static_cast<char>(a.type));
    key.append(reinterpret_cast<const char*>(a.bytes.data()), a.bytes.size());
    if (auto it = declared.find(key); it != declared.end()) return it->second;
    const std::string name = std::string(role) + "_" + std::to_string(++role_counts[role]);
    std::string text = std::string(element_type_name(a.type)) + " " + name + "[] = {";
    const std::size_t n = a.count();
    const bool wrap = n > 8;
    for (std::size_t i = 0; i < n; ++i) {
      if (i) text += ",";
      text += wrap && i % 8 == 0 ? "\n  " : " ";
      text += element_literal(a, i);
    }
    text += wrap ? "\n};" : " };";
    add(std::move(text), StmtKind::Declaration);
    declared.emplace(std::move(key), name);
    return name;
  }

  static std::string element_literal(const OwnedArray& a, std::size_t i) {
    const std::byte* p = a.bytes.data() + i * element_size(a.type);
    const auto load = [&](auto x) {
      std::memcpy(&x, p, sizeof x);
      return x;
    };
    switch (a.type) {
      case ElementType::Byte: return std::to_string(load(int8_t{}));
      case ElementType::UByte: return std::to_string(load(uint8_t{}));
      case ElementType::Short: return std::to_string(load(int16_t{}));
      case ElementType::UShort: return std::to_string(load(uint16_t{}));
      case ElementType::Int: {
        const int32_t v = load(int32_t{});
        return v == INT32_MIN ? "(-2147483647 - 1)" : std::to_string(v);
      }
      case ElementType::UInt: return std::to_string(load(uint32_t{})) + "u";
      case ElementType::Float: return float_literal(load(float{}), "an array");
      case ElementType::Double: return double_literal(load(double{}), "an array");
    }
    return "0";
  }

  std::string scalar_literal(const FnInfo& info, std::size_t i, const OwnedArg& a) const {
    const detail::ParamInfo& p = info.params[i];
    switch (p.type) {
      case Param::Enum: return enum_literal(p.domain, a.integer);
      case Param::Bitfield: return p.domain == Domain::ClearMask ? clear_mask_literal(a.integer) : hex(a.integer);
      case Param::Boolean: return a.integer == 0 ? "GL_FALSE" : a.integer == 1 ? "GL_TRUE" : std::to_string(a.integer);
      case Param::CUInt:
        return info.fn == Fn::glutInitDisplayMode ? display_mode_literal(static_cast<uint32_t>(a.integer))
                                                   : std::to_string(static_cast<uint32_t>(a.integer)) + "u";
      case Param::UInt: return std::to_string(static_cast<uint32_t>(a.integer)) + "u";
      case Param::Int: case Param::Sizei: case Param::CInt: {
        const auto v = static_cast<int32_t>(a.integer);
        return v == INT32_MIN ? "(-2147483647 - 1)" : std::to_string(v);
      }
      case Param::UByte: return std::to_string(static_cast<uint8_t>(a.integer));
      case Param::UShort: return std::to_string(static_cast<uint16_t>(a.integer));
      case Param::Float: case Param::ClampF: return float_literal(static_cast<float>(a.real), info.name.data());
      default: return double_literal(a.real, info.name.data());  // GLdouble, GLclampd, GLUT's double
    }
  }

  std::string call_text(const Command& c, const char* role = "params") {
    const FnInfo& info = call_info(c.fn);
    std::string text = std::string(info.name) + "(";
    for (std::size_t i = 0; i < info.argc; ++i) {
      if (i) text += ", ";
      const OwnedArg& a = c.args[i];
      text += detail::is_pointer(info.params[i].type) ? declare(role, *a.array) : scalar_literal(info, i, a);
    }
    return text + ");";
  }

  // ----------------------------------------------------------- frames

  bool ends_frame(Fn fn) const {
    return fn == Fn::glutSwapBuffers || ((fn == Fn::Flush || fn == Fn::Finish) && !(display_mode & kGlutDouble));
  }

  void frame_comment() {
    if (!frame_comment_due) return;
    frame_comment_due = false;
    add("/* frame " + std::to_string(frame) + " */", StmtKind::Comment);
  }

  // A statement of the scene's own stream (not a declaration), and what it does to frames.
  void statement(std::string text, StmtKind kind, Fn fn, bool first_teapot = false) {
    frame_comment();
    const bool end = ends_frame(fn);
    add(std::move(text), end ? StmtKind::FrameEnd : kind, first_teapot);
    if (end) {
      // A glFlush/glFinish right before: the same frame (as the parser counts it).
      if (!last_was_flush) {
        if (frame == options.last_frame) stopped = true;
        ++frame;
        frame_comment_due = true;
      }
      last_was_flush = fn == Fn::Flush || fn == Fn::Finish;
    } else {
      last_was_flush = false;
    }
  }

  // ----------------------------------------------------------- scene layer: commands

  static bool is_attribute(Fn fn) {
    return (fn >= Fn::Normal3f && fn <= Fn::Color4ubv) || (fn >= Fn::Materialf && fn <= Fn::Materialiv) ||
           (fn >= Fn::TexCoord1f && fn <= Fn::TexCoord4dv);
  }
  static bool is_vertex(Fn fn) { return fn >= Fn::Vertex2f && fn <= Fn::Vertex4dv; }
  static bool valid_mode(int64_t mode) { return mode >= 0 && mode <= 9; }

  void emit(const Command& c) {
    if (stopped) return;
    if (in_block) {
      block.push_back(c);
      if (c.kind == Command::Kind::Call && c.fn == Fn::End) flush_block();
      return;
    }
    switch (c.kind) {
      case Command::Kind::ArrayDraw: emit_array_draw(c); return;
      case Command::Kind::ArrayElement:
        block.push_back(c);  // outside glBegin/glEnd: a block of its own
        flush_block();
        return;
      case Command::Kind::CallList: return;  // expanded by the program layer
      case Command::Kind::Call: break;
    }
    if (c.fn == Fn::Begin && valid_mode(c.args[0].integer)) {
      in_block = true;
      block.push_back(c);
      return;
    }
    emit_call(c, StmtKind::State);
  }

  void emit_call(const Command& c, StmtKind kind) {
    const FnInfo& info = call_info(c.fn);
    if (info.flags & detail::kDraws) kind = StmtKind::Draw;
    bool first_teapot = false;
    if (c.fn == Fn::glutSolidTeapot || c.fn == Fn::glutWireTeapot) {
      bool& seen = teapot_seen[c.fn == Fn::glutWireTeapot];
      first_teapot = !seen;
      seen = true;
    }
    statement(call_text(c), kind, c.fn, first_teapot);
  }

  // The scene's client arrays made to match what a draw reads.
  void set_client_arrays(const ArraySnapshot (&arrays)[kArrayKinds]) {
    for (int k = 0; k < kArrayKinds; ++k) {
      SceneArray& s = scene_client[k];
      const ArraySnapshot& a = arrays[k];
      if (s.enabled != a.enabled || !s.known) {
        const std::string cs = enum_literal(Domain::ClientState, kClientState[k]);
        statement(std::string(a.enabled ? "glEnableClientState(" : "glDisableClientState(") + cs + ");",
                  StmtKind::State, a.enabled ? Fn::EnableClientState : Fn::DisableClientState);
        s.enabled = a.enabled;
      }
      if (!a.enabled) {
        s.known = true;
        continue;
      }
      const std::string name = declare(kArrayRole[k], a.data);
      if (!s.known || s.name != name || s.size != a.size || s.gl_type != a.gl_type) {
        const std::string type = enum_literal(Domain::ColorType, a.gl_type);  // names all eight types
        std::string text = std::string(fn_name(kPointerFn[k])) + "(";
        if (k != kNormal) text += std::to_string(a.size) + ", ";
        text += type + ", 0, " + name + ");";
        statement(std::move(text), StmtKind::State, kPointerFn[k]);
        s.name = name;
        s.size = a.size;
        s.gl_type = a.gl_type;
        s.known = true;
      }
    }
  }

  void emit_array_draw(const Command& c) {
    set_client_arrays(c.arrays);
    statement(call_text(c, "indices"), StmtKind::Draw, c.fn);
  }

  // A glBegin/glEnd block (or a lone glArrayElement): glArrayElement needs the arrays set before
  // glBegin (gl*Pointer is an error inside), so the block is written once it is whole.
  void flush_block() {
    in_block = false;
    std::vector<Command> b = std::move(block);
    block.clear();
    // The arrays glArrayElement reads, gathered from every element of the block.
    ArraySnapshot arrays[kArrayKinds];
    bool any_element = false;
    for (const Command& c : b) {
      if (c.kind != Command::Kind::ArrayElement) continue;
      any_element = true;
      for (int k = 0; k < kArrayKinds; ++k) {
        const ArraySnapshot& e = c.arrays[k];
        ArraySnapshot& a = arrays[k];
        if (!e.enabled) continue;
        if (a.enabled && (a.size != e.size || a.gl_type != e.gl_type))
          throw StreamError("the client arrays changed inside one glBegin/glEnd block");
        a.enabled = true;
        a.size = e.size;
        a.gl_type = e.gl_type;
        a.data.type = e.data.type;
        const std::size_t element_bytes = e.data.bytes.size();
        const auto index = static_cast<std::size_t>(c.element);
        if (a.data.bytes.size() < (index + 1) * element_bytes) a.data.bytes.resize((index + 1) * element_bytes);
        std::memcpy(a.data.bytes.data() + index * element_bytes, e.data.bytes.data(), element_bytes);
      }
    }
    if (any_element) set_client_arrays(arrays);
    for (const Command& c : b) {
      if (c.kind == Command::Kind::ArrayElement) {
        statement("glArrayElement(" + std::to_string(c.element) + ");", StmtKind::BlockVertex, Fn::ArrayElement);
        continue;
      }
      if (c.kind != Command::Kind::Call) continue;
      StmtKind kind = StmtKind::State;
      if (c.fn == Fn::Begin) kind = StmtKind::BlockBegin;
      else if (c.fn == Fn::End) kind = StmtKind::BlockEnd;
      else if (is_vertex(c.fn)) kind = StmtKind::BlockVertex;
      else if (is_attribute(c.fn)) kind = StmtKind::BlockAttribute;
      statement(call_text(c), kind, c.fn);
    }
  }

  // ----------------------------------------------------------- finishing

  std::string text() {
    if (in_block) flush_block();  // a glBegin never closed: written as it was
    std::vector<const Stmt*> kept;
    kept.reserve(stmts.size());
    const int first = options.first_frame;
    // Frames before the first kept one keep their state; their drawing is dropped when the first
    // kept frame clears the window before it draws (nothing drawn earlier can show), else it is
    // kept and shows in the first kept frame, as it did in the program.
    bool drop_drawing = false;
    if (first > 0) {
      const uint64_t full = (display_mode & kGlutDepth) ? 0x4100u : 0x4000u;
      for (const Stmt& s : stmts) {
        if (s.frame < first || s.kind == StmtKind::Declaration || s.kind == StmtKind::Comment) continue;
        if (s.kind == StmtKind::Draw || s.kind == StmtKind::BlockBegin) {
          drop_drawing = s.text.starts_with("glClear(") && clears(s.text, full);
          break;
        }
      }
    }
    for (const Stmt& s : stmts) {
      if (s.frame < first) {
        if (s.kind == StmtKind::FrameEnd || s.kind == StmtKind::Comment) continue;
        if (drop_drawing && !s.first_teapot &&
            (s.kind == StmtKind::Draw || s.kind == StmtKind::BlockBegin || s.kind == StmtKind::BlockVertex ||
             s.kind == StmtKind::BlockEnd))
          continue;
      }
      kept.push_back(&s);
    }
    std::string out = "/*";
    for (std::size_t at = 0; at <= options.header.size();) {
      const std::size_t nl = std::min(options.header.find('\n', at), options.header.size());
      std::string line = options.header.substr(at, nl - at);
      for (std::size_t p; (p = line.find("*/")) != std::string::npos;) line.replace(p, 2, "* /");
      out += (at == 0 ? " " : " * ") + line + "\n";
      at = nl + 1;
    }
    out += " */\n";
    out += "glutInitWindowSize(" + std::to_string(width) + ", " + std::to_string(height) + ");\n";
    out += "glutInitDisplayMode(" + display_mode_literal(display_mode) + ");\n";
    for (const Stmt* s : kept) {
      out += s->text;
      out += '\n';
    }
    return out;
  }

  static bool clears(const std::string& text, uint64_t need) {
    uint64_t bits = 0;
    if (text.find("GL_COLOR_BUFFER_BIT") != std::string::npos) bits |= 0x4000;
    if (text.find("GL_DEPTH_BUFFER_BIT") != std::string::npos) bits |= 0x0100;
    return (bits & need) == need;
  }

  // ----------------------------------------------------------- program layer

  // Copies `count` elements of `type` from a pointer argument, within what its memory holds.
  static OwnedArray copy(const Memory& m, ElementType type, std::size_t count, const char* what) {
    OwnedArray a;
    a.type = type;
    const std::size_t need = count * element_size(type);
    if (m.bytes != Memory::kUnbounded && m.bytes < need)
      throw StreamError(std::string(what) + " reads " + std::to_string(need) + " bytes, but the program's data holds " +
                        std::to_string(m.bytes));
    if (need && !m.data) throw StreamError(std::string(what) + " reads through a null pointer");
    a.bytes.resize(need);
    if (need) std::memcpy(a.bytes.data(), m.data, need);
    return a;
  }

  Command make_call(Fn fn, std::span<const ProgramArg> args) {
    const FnInfo& info = call_info(fn);
    if (args.size() != info.argc)
      throw StreamError(std::string(info.name) + " takes " + std::to_string(info.argc) + " arguments, got " +
                        std::to_string(args.size()));
    Command c;
    c.fn = fn;
    c.args.resize(info.argc);
    Call probe;  // the integer arguments, for the pname-dependent read counts
    probe.fn = fn;
    probe.argc = info.argc;
    for (std::size_t i = 0; i < info.argc; ++i) {
      c.args[i].integer = args[i].integer;
      c.args[i].real = args[i].real;
      probe.args[i].integer = args[i].integer;
    }
    for (std::size_t i = 0; i < info.argc; ++i) {
      const Param p = info.params[i].type;
      if (!detail::is_pointer(p)) continue;
      std::optional<ElementType> type = detail::pointee(p);
      std::size_t count = 0;
      if (fn == Fn::TexImage1D || fn == Fn::TexImage2D) {
        if (const auto read = detail::image_read(probe, unpack); read && !program_in_begin) {
          type = read->element;
          count = read->values;
        }
      } else {
        count = static_cast<std::size_t>(detail::values_read(info, probe));
      }
      if (!type) type = ElementType::UByte;
      if (count == 0) {  // a GL error that reads nothing: the scene still needs an array
        OwnedArray zero;
        zero.type = *type;
        zero.bytes.assign(element_size(*type), std::byte{0});
        c.args[i].array = std::move(zero);
      } else {
        c.args[i].array = copy(args[i].memory, *type, count, info.name.data());
      }
    }
    return c;
  }

  // What a draw reads of each enabled client array: elements [0, last], the ones in `used` copied.
  void snapshot(ArraySnapshot (&out)[kArrayKinds], const std::vector<uint8_t>& used, std::size_t last,
                const char* what) const {
    for (int k = 0; k < kArrayKinds; ++k) {
      const ClientArray& a = client[k];
      ArraySnapshot& s = out[k];
      s.enabled = a.enabled;
      if (!a.enabled) continue;
      const auto type = gl_element_type(a.gl_type);
      if (!type || !a.bound) throw StreamError(std::string(what) + " reads " + kArrayRole[k] + " no gl*Pointer set");
      s.size = k == kNormal ? 3 : a.size;
      s.gl_type = a.gl_type;
      s.data.type = *type;
      const std::size_t es = element_size(*type), element = static_cast<std::size_t>(s.size) * es;
      const std::size_t stride = a.stride ? static_cast<std::size_t>(a.stride) : element;
      s.data.bytes.assign((last + 1) * element, std::byte{0});
      for (std::size_t i = 0; i <= last; ++i) {
        if (!used[i]) continue;
        const std::size_t at = i * stride;
        if (a.memory.bytes != Memory::kUnbounded && at + element > a.memory.bytes)
          throw StreamError(std::string(what) + " reads " + kArrayRole[k] + " element " + std::to_string(i) +
                            ", past the " + std::to_string(a.memory.bytes) + " bytes the program's array holds");
        std::memcpy(s.data.bytes.data() + i * element, static_cast<const std::byte*>(a.memory.data) + at, element);
      }
    }
  }

  void run(const Command& c) {
    if (compiling) {
      compiling->commands.push_back(c);
      if (!compiling->execute) return;
    }
    execute(c);
  }

  void execute(const Command& c) {
    if (c.kind == Command::Kind::CallList) {
      expand(c.list);
      return;
    }
    emit(c);
  }

  void expand(uint32_t list) {
    auto it = lists.find(list);
    if (it == lists.end() || nesting >= kMaxListNesting) return;  // GL ignores undefined lists
    ++nesting;
    const std::vector<Command> commands = it->second;  // a list may delete or redefine itself
    for (const Command& c : commands) execute(c);
    --nesting;
  }

  void program_call(Fn fn, std::span<const ProgramArg> args) {
    const auto n = [&](std::size_t i) { return args[i].integer; };
    switch (fn) {
      // Client state: executed at once, never compiled (GL 2.1 section 5.4).
      case Fn::VertexPointer: case Fn::NormalPointer: case Fn::ColorPointer: case Fn::TexCoordPointer: {
        const ArrayKind k = fn == Fn::VertexPointer ? kVertex : fn == Fn::NormalPointer ? kNormal
                            : fn == Fn::ColorPointer ? kColor : kTexCoord;
        const std::size_t type_arg = k == kNormal ? 0 : 1, stride_arg = type_arg + 1, ptr_arg = stride_arg + 1;
        const int size = k == kNormal ? 3 : static_cast<int>(n(0));
        const bool size_ok = k == kNormal || (k == kVertex ? size >= 2 && size <= 4
                                              : k == kColor ? size == 3 || size == 4
                                                            : size >= 1 && size <= 4);
        const bool ok = !program_in_begin && size_ok && gl_element_type(n(type_arg)) && n(stride_arg) >= 0;
        if (!ok) {
          // A GL error: written as it was (with a one-element array), so the reference raises it;
          // what the scene's pointer is afterwards is not mirrored, so the next draw sets it again.
          Command c;
          c.fn = fn;
          for (const ProgramArg& a : args) c.args.push_back(OwnedArg{a.integer, a.real, std::nullopt});
          c.args[ptr_arg].array = OwnedArray{gl_element_type(n(type_arg)).value_or(ElementType::Float), {}};
          c.args[ptr_arg].array->bytes.assign(element_size(c.args[ptr_arg].array->type), std::byte{0});
          execute(c);  // client state: executed at once, never compiled
          scene_client[k].known = false;
          return;
        }
        ClientArray& a = client[k];
        a.size = size;
        a.gl_type = n(type_arg);
        a.stride = n(stride_arg);
        a.memory = args[ptr_arg].memory;
        a.bound = true;
        return;
      }
      case Fn::EnableClientState: case Fn::DisableClientState: {
        const auto k = array_kind(n(0));
        if (!k || program_in_begin) {  // a GL error: written as it was
          execute(make_call(fn, args));
          return;
        }
        client[*k].enabled = fn == Fn::EnableClientState;
        return;
      }
      case Fn::PixelStorei: case Fn::PixelStoref:
        if (!program_in_begin) unpack.apply(n(0), fn == Fn::PixelStorei ? n(1) : static_cast<int64_t>(args[1].real));
        run(make_call(fn, args));  // kept: the reference reads texture images with it
        return;
      case Fn::Flush: case Fn::Finish:
        execute(make_call(fn, args));  // executed at once, never compiled
        return;
      case Fn::DrawArrays: {
        const int64_t first = n(1), count = n(2);
        if (program_in_begin || !valid_mode(n(0)) || count <= 0 || first < 0) break;  // an error, or draws nothing
        std::vector<uint8_t> used(static_cast<std::size_t>(first + count), 0);
        std::fill(used.begin() + first, used.end(), uint8_t{1});
        Command c = make_call(fn, args);
        c.kind = Command::Kind::ArrayDraw;
        snapshot(c.arrays, used, static_cast<std::size_t>(first + count - 1), "glDrawArrays");
        run(c);
        return;
      }
      case Fn::DrawElements: {
        const int64_t count = n(1);
        const auto itype = n(2);
        const std::size_t isize = itype == 0x1401 ? 1 : itype == 0x1403 ? 2 : itype == 0x1405 ? 4 : 0;
        if (program_in_begin || !valid_mode(n(0)) || count <= 0 || isize == 0) {
          // An error (or nothing drawn): written with a one-index array.
          Command c;
          c.fn = fn;
          c.args = {owned(n(0)), owned(count), owned(itype), OwnedArg{}};
          c.args[3].array = OwnedArray{isize == 2 ? ElementType::UShort : isize == 4 ? ElementType::UInt : ElementType::UByte, {}};
          c.args[3].array->bytes.assign(std::max<std::size_t>(isize, 1), std::byte{0});
          run(c);
          return;
        }
        const ElementType et = isize == 1 ? ElementType::UByte : isize == 2 ? ElementType::UShort : ElementType::UInt;
        Command c;
        c.fn = fn;
        c.kind = Command::Kind::ArrayDraw;
        c.args = {owned(n(0)), owned(count), owned(itype), OwnedArg{}};
        c.args[3].array = copy(args[3].memory, et, static_cast<std::size_t>(count), "glDrawElements");
        std::size_t last = 0;
        const auto index = [&](std::size_t i) -> std::size_t {
          const std::byte* p = c.args[3].array->bytes.data() + i * isize;
          if (isize == 1) return static_cast<std::size_t>(*reinterpret_cast<const uint8_t*>(p));
          uint32_t v = 0;
          std::memcpy(&v, p, isize);
          return v;
        };
        for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) last = std::max(last, index(i));
        if (last >= (std::size_t{1} << 28)) throw StreamError("glDrawElements reads vertex " + std::to_string(last));
        std::vector<uint8_t> used(last + 1, 0);
        for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) used[index(i)] = 1;
        snapshot(c.arrays, used, last, "glDrawElements");
        run(c);
        return;
      }
      case Fn::ArrayElement: {
        const int64_t i = n(0);
        if (i < 0 || i >= (int64_t{1} << 28)) break;  // written as it was: an error (or an error in the scene)
        Command c;
        c.kind = Command::Kind::ArrayElement;
        c.fn = fn;
        c.element = i;
        std::vector<uint8_t> used(static_cast<std::size_t>(i) + 1, 0);
        used.back() = 1;
        ArraySnapshot whole[kArrayKinds];
        snapshot(whole, used, static_cast<std::size_t>(i), "glArrayElement");
        for (int k = 0; k < kArrayKinds; ++k) {
          c.arrays[k] = std::move(whole[k]);
          if (!c.arrays[k].enabled) continue;
          // Keep only element i's bytes.
          std::vector<std::byte>& b = c.arrays[k].data.bytes;
          const std::size_t element = b.size() / (static_cast<std::size_t>(i) + 1);
          b.erase(b.begin(), b.end() - static_cast<std::ptrdiff_t>(element));
        }
        run(c);
        return;
      }
      case Fn::Begin:
        if (!program_in_begin && valid_mode(n(0))) program_in_begin = true;
        break;
      case Fn::End: program_in_begin = false; break;
      default: break;
    }
    run(make_call(fn, args));
  }
};

ProgramStream::ProgramStream(StreamOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
}
ProgramStream::~ProgramStream() = default;

void ProgramStream::window(int width, int height, uint32_t display_mode) {
  impl_->width = width;
  impl_->height = height;
  impl_->display_mode = display_mode;
  impl_->window_written = true;
}

void ProgramStream::call(Fn fn, std::span<const ProgramArg> args) {
  if (impl_->stopped) return;
  impl_->program_call(fn, args);
}

void ProgramStream::new_list(uint32_t list, uint32_t mode) {
  if (impl_->compiling || list == 0 || impl_->program_in_begin) return;  // GL errors: nothing is compiled
  impl_->compiling = Impl::Compiling{list, mode == kCompileAndExecute, {}};
}

void ProgramStream::end_list() {
  if (!impl_->compiling) return;
  impl_->lists[impl_->compiling->list] = std::move(impl_->compiling->commands);
  impl_->compiling.reset();
}

void ProgramStream::call_list(uint32_t list) {
  Command c;
  c.kind = Command::Kind::CallList;
  c.list = list;
  impl_->run(c);
}

void ProgramStream::call_lists(int64_t n, uint32_t type, const Memory& lists) {
  if (n <= 0) return;
  const std::size_t size = type == 0x1400 || type == 0x1401 ? 1 : type == 0x1402 || type == 0x1403 || type == 0x1407 ? 2
                           : type == 0x1408 ? 3 : 4;  // GL_2_BYTES 0x1407, GL_3_BYTES 0x1408, GL_4_BYTES 0x1409
  const OwnedArray names = Impl::copy(lists, ElementType::UByte, static_cast<std::size_t>(n) * size, "glCallLists");
  const auto* p = reinterpret_cast<const unsigned char*>(names.bytes.data());
  for (int64_t i = 0; i < n; ++i, p += size) {
    int64_t offset = 0;
    switch (type) {
      case 0x1400: offset = static_cast<int8_t>(p[0]); break;
      case 0x1401: offset = p[0]; break;
      case 0x1402: { int16_t v; std::memcpy(&v, p, 2); offset = v; break; }
      case 0x1403: { uint16_t v; std::memcpy(&v, p, 2); offset = v; break; }
      case 0x1404: { int32_t v; std::memcpy(&v, p, 4); offset = v; break; }
      case 0x1405: { uint32_t v; std::memcpy(&v, p, 4); offset = v; break; }
      case 0x1406: { float v; std::memcpy(&v, p, 4); offset = static_cast<int64_t>(v); break; }
      case 0x1407: offset = p[0] * 256 + p[1]; break;
      case 0x1408: offset = (p[0] * 256 + p[1]) * 256 + p[2]; break;
      case 0x1409: offset = ((int64_t{p[0]} * 256 + p[1]) * 256 + p[2]) * 256 + p[3]; break;
      default: return;  // GL_INVALID_ENUM
    }
    call_list(static_cast<uint32_t>(impl_->list_base + offset));
  }
}

void ProgramStream::list_base(uint32_t base) { impl_->list_base = base; }

void ProgramStream::delete_lists(uint32_t list, int64_t range) {
  for (int64_t i = 0; i < range; ++i) impl_->lists.erase(list + static_cast<uint32_t>(i));
}

bool ProgramStream::compiling_list() const { return impl_->compiling.has_value(); }

void ProgramStream::set_header(std::string header) { impl_->options.header = std::move(header); }

void ProgramStream::comment(const std::string& text) {
  std::string t = text;
  for (std::size_t p; (p = t.find("*/")) != std::string::npos;) t.replace(p, 2, "* /");
  impl_->frame_comment();
  impl_->add("/* " + t + " */", Impl::StmtKind::Comment);
}

int ProgramStream::frames_ended() const { return impl_->frame; }
bool ProgramStream::done() const { return impl_->stopped; }

std::string ProgramStream::finish() { return impl_->text(); }

}  // namespace fl::scenes
