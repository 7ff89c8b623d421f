// The scene language's statements: calls and array declarations. The grammar accepted (EBNF; the
// lexical rules are C's: // and /* */ comments, any whitespace, no preprocessor, no strings):
//
//   scene          = { statement } ;
//   statement      = ";" | call ";" | declaration ";" ;
//   call           = function-name "(" [ argument { "," argument } ] ")" ;
//   argument       = expression                        (* non-pointer parameter *)
//                  | pointer ;                         (* pointer parameter *)
//   pointer        = [ "(" type-name "*" { qualifier } ")" ]
//                    ( "&" array-name "[" expression "]" | array-name { ("+" | "-") multiplicative } ) ;
//   declaration    = specifier { specifier } init-declarator { "," init-declarator } ;
//   specifier      = "static" | qualifier | type-word ;
//   init-declarator = identifier "[" [ expression ] "]" "=" "{" expression { "," expression } [ "," ] "}" ;
//   expression     = xor { "|" xor } ;
//   xor            = and { "^" and } ;
//   and            = shift { "&" shift } ;
//   shift          = additive { ("<<" | ">>") additive } ;
//   additive       = multiplicative { ("+" | "-") multiplicative } ;
//   multiplicative = unary { ("*" | "/" | "%") unary } ;
//   unary          = ("+" | "-" | "~") unary | "(" type-name ")" unary | primary ;
//   primary        = number | macro-name | array-name "[" expression "]" | "(" expression ")" ;
//   type-name      = { qualifier } type-word { type-word | qualifier } ;  (* a C arithmetic type *)
//   qualifier      = "const" | "volatile" ;
//   type-word      = "void" | "char" | "short" | "int" | "long" | "float" | "double" | "signed" | "unsigned"
//                  | "GLfloat" | "GLdouble" | "GLint" | "GLuint" | "GLshort" | "GLushort" | "GLbyte" | "GLubyte"
//                  | "GLenum" | "GLbitfield" | "GLboolean" | "GLsizei" | "GLclampf" | "GLclampd"
//                  | "GLint64" | "GLuint64" | "GLvoid" ;
//   number         = C99 integer or floating constant (decimal, octal, hexadecimal, suffixes) ;
//   macro-name     = a numeric macro of <GL/gl.h> or <GL/glut.h>: GL_*, GLU_*, GLUT_* ;
#include "fixedlight/scenes/parser.h"

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <type_traits>
#include <unordered_map>

#include "call_checks.h"
#include "call_table.h"
#include "const_expr.h"
#include "gl_names.h"
#include "glu_matrices.h"
#include "lexer.h"
#include "parse_limits.h"
#include "unmodelled.h"

namespace fl::scenes {

namespace detail {
namespace {

constexpr uint32_t kGlutDisplayModesModelled = kGlutDouble | kGlutDepth;
// Buffers a window may ask for that the scene's window has not: accepted with a note (what they
// would be used for is not comparable, or not supported).
constexpr EnumName kGlutDisplayModesAccepted[] = {
    {0x0004, "GLUT_ACCUM"}, {0x0008, "GLUT_ALPHA"}, {0x0020, "GLUT_STENCIL"}, {0x0080, "GLUT_MULTISAMPLE"},
    {0x0100, "GLUT_STEREO"},
};
constexpr std::string_view kDisplayModesAcceptedWhy =
    "the window has an RGBA8 colour buffer (alpha included) and a 24-bit depth buffer only: no stencil, "
    "accumulation, multisample or stereo buffer; frames that would use one are not comparable";
constexpr std::string_view kStencilAccumClearWhy =
    "the window has no stencil or accumulation buffer: glClear leaves those alone (frames that use the stencil "
    "test are not comparable)";
constexpr EnumName kGlutDisplayModesNotModelled[] = {{0x0001, "GLUT_INDEX"}, {0x0200, "GLUT_LUMINANCE"}};
constexpr std::string_view kDisplayModesNote =
    "it models GLUT_RGB or GLUT_RGBA, GLUT_SINGLE or GLUT_DOUBLE, and GLUT_DEPTH, and accepts GLUT_ALPHA, "
    "GLUT_STENCIL, GLUT_ACCUM, GLUT_MULTISAMPLE and GLUT_STEREO";

// GLUT calls a pasted program makes that only concern its window and event loop: accepted with a
// note and ignored (their arguments are skipped, whatever they are: strings, callbacks, &argc).
// What the window is comes from glutInitWindowSize and glutInitDisplayMode.
constexpr std::string_view kWindowSystemCalls[] = {
    "glutInit", "glutInitWindowPosition", "glutCreateWindow", "glutDestroyWindow", "glutSetWindow",
    "glutSetWindowTitle", "glutSetIconTitle", "glutShowWindow", "glutHideWindow", "glutIconifyWindow",
    "glutPositionWindow", "glutFullScreen", "glutPopWindow", "glutPushWindow", "glutSetCursor", "glutWarpPointer",
    "glutDisplayFunc", "glutReshapeFunc", "glutKeyboardFunc", "glutKeyboardUpFunc", "glutSpecialFunc",
    "glutSpecialUpFunc", "glutMouseFunc", "glutMotionFunc", "glutPassiveMotionFunc", "glutEntryFunc",
    "glutVisibilityFunc", "glutWindowStatusFunc", "glutIdleFunc", "glutTimerFunc", "glutCloseFunc",
    "glutWMCloseFunc", "glutMouseWheelFunc", "glutMenuStatusFunc", "glutMenuStateFunc", "glutCreateMenu",
    "glutDestroyMenu", "glutSetMenu", "glutAddMenuEntry", "glutAddSubMenu", "glutChangeToMenuEntry",
    "glutChangeToSubMenu", "glutRemoveMenuItem", "glutAttachMenu", "glutDetachMenu", "glutMainLoop",
    "glutMainLoopEvent", "glutLeaveMainLoop", "glutPostRedisplay", "glutPostWindowRedisplay", "glutSetOption",
    "glutIgnoreKeyRepeat", "glutSetKeyRepeat", "glutInitContextVersion", "glutInitContextFlags",
    "glutInitContextProfile", "glutInitDisplayString", "glutReportErrors",
};
constexpr std::string_view kWindowSystemWhy =
    "window-system calls are ignored: the window is the one glutInitWindowSize and glutInitDisplayMode describe, "
    "and a scene file runs no callbacks";

// Frames that end between glBegin and glEnd (conformance/src/engine_backend.cpp end_frame).
constexpr std::string_view kFrameInsideBeginWhy =
    "GL 2.1 section 2.6.3 makes glFlush, glFinish and glReadPixels INVALID_OPERATION between glBegin and glEnd "
    "(and glutSwapBuffers begins with glFlush), so such a frame cannot be read: both sides show the last frame read "
    "before it, the open primitive is drawn after its glEnd, into a later frame, and the GL error is the next "
    "glGetError's, after glEnd";
constexpr std::string_view kSceneEndsInsideBeginWhy =
    "the open primitive is never drawn, and glRenderMode cannot leave feedback mode between glBegin and glEnd "
    "(INVALID_OPERATION, GL 2.1 section 2.6.3), so neither side reads any feedback: no vertex is compared; the last "
    "frame shows the last frame read before it";

// C's statement keywords: a scene file is straight-line calls.
constexpr std::string_view kStatementKeywords[] = {"if", "else", "for", "while", "do", "switch", "case", "default",
                                                   "return", "break", "continue", "goto"};

constexpr std::string_view kCKeywords[] = {
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else", "enum",
    "extern", "float", "for", "goto", "if", "inline", "int", "long", "register", "restrict", "return",
    "short", "signed", "sizeof", "static", "struct", "switch", "typedef", "union", "unsigned", "void",
    "volatile", "while", "_Bool", "_Complex", "_Imaginary",
};
// Object-like macros of <stdlib.h>, which freeglut_std.h includes.
constexpr std::string_view kStdlibMacros[] = {"NULL", "EXIT_SUCCESS", "EXIT_FAILURE", "RAND_MAX", "MB_CUR_MAX"};

template <class Range>
bool contains(const Range& r, std::string_view s) {
  for (std::string_view x : r)
    if (x == s) return true;
  return false;
}

Scalar scalar_of(ElementType t) {
  switch (t) {
    case ElementType::Byte: return Scalar::SChar;
    case ElementType::UByte: return Scalar::UChar;
    case ElementType::Short: return Scalar::Short;
    case ElementType::UShort: return Scalar::UShort;
    case ElementType::Int: return Scalar::Int;
    case ElementType::UInt: return Scalar::UInt;
    case ElementType::Float: return Scalar::Float;
    case ElementType::Double: return Scalar::Double;
  }
  return Scalar::Int;
}

std::optional<ElementType> element_type_of(Scalar s) {
  switch (s) {
    case Scalar::SChar: return ElementType::Byte;
    case Scalar::UChar: return ElementType::UByte;
    case Scalar::Short: return ElementType::Short;
    case Scalar::UShort: return ElementType::UShort;
    case Scalar::Int: return ElementType::Int;
    case Scalar::UInt: return ElementType::UInt;
    case Scalar::Float: return ElementType::Float;
    case Scalar::Double: return ElementType::Double;
    default: return std::nullopt;
  }
}

// Stores `v` (already converted to the element type) at the end of `storage`.
void append_element(std::vector<std::byte>& storage, ElementType t, const CValue& v) {
  const std::size_t at = storage.size();
  storage.resize(at + element_size(t));
  std::byte* out = storage.data() + at;
  const auto put = [&](auto x) { std::memcpy(out, &x, sizeof x); };
  switch (t) {
    case ElementType::Byte: put(static_cast<int8_t>(v.as_int64())); break;
    case ElementType::UByte: put(static_cast<uint8_t>(v.as_int64())); break;
    case ElementType::Short: put(static_cast<int16_t>(v.as_int64())); break;
    case ElementType::UShort: put(static_cast<uint16_t>(v.as_int64())); break;
    case ElementType::Int: put(static_cast<int32_t>(v.as_int64())); break;
    case ElementType::UInt: put(static_cast<uint32_t>(v.bits)); break;
    case ElementType::Float: put(static_cast<float>(v.real)); break;
    case ElementType::Double: put(static_cast<double>(v.real)); break;
  }
}

// An array element as a C value: the element's type after the integer promotions.
CValue element_value(const ArrayDecl& a, std::size_t i) {
  const double v = a.value(i);
  switch (a.type) {
    case ElementType::Float: return CValue::floating(CType::Float, v);
    case ElementType::Double: return CValue::floating(CType::Double, v);
    case ElementType::UInt: return CValue::integer(CType::UInt, static_cast<uint64_t>(v));
    default: return CValue::of_int(static_cast<int32_t>(v));
  }
}

// "256 MiB", "64 Mi (67108864)": limits as the messages quote them.
std::string size_text(std::size_t bytes) {
  if (bytes % (std::size_t{1} << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}
std::string count_text(std::size_t n) {
  if (n % (std::size_t{1} << 20) == 0) return std::to_string(n >> 20) + " Mi (" + std::to_string(n) + ")";
  return std::to_string(n);
}

std::string plural_args(std::size_t n) { return std::to_string(n) + (n == 1 ? " argument" : " arguments"); }

class Parser final : public NameResolver {
 public:
  Parser(std::string_view text, std::shared_ptr<const std::string> file, const ParseLimits& limits)
      : lex_(text, std::move(file)), checker_(scene_.arrays), limits_(limits) {}

  Scene run(const std::string& path) {
    scene_.path = path;
    while (lex_.peek().kind != Tok::End) statement();
    // The end of the file ends one more frame only if it would show something new.
    if (scene_.frame_ends.empty() || drawn_since_frame_end_) {
      scene_.frame_ends.push_back(scene_.calls.size());
      tracker_.end_frame();
    }
    if (open_begin_) notes_.add("scene ends inside glBegin/glEnd", kSceneEndsInsideBeginWhy, "glBegin", *open_begin_);
    scene_.frames = tracker_.take();
    scene_.notes = notes_.take();
    return std::move(scene_);
  }

  CValue value_of(const Token& name, Lexer& lex) override;

 private:
  // ---- statements ----

  void statement() {
    const Token t = lex_.peek();
    if (t.kind == Tok::Semicolon) {
      lex_.next();  // an empty statement, as C allows
      return;
    }
    if (t.kind == Tok::LBrace || t.kind == Tok::RBrace) unsupported_construct(t, "blocks ('{' ... '}')");
    if (t.kind == Tok::Other && (t.text == "++" || t.text == "--")) unsupported_construct(t, "assignments");
    if (t.kind != Tok::Identifier) lex_.fail(t, "expected a call or an array declaration, got " + describe(t));
    if (contains(kStatementKeywords, t.text))
      unsupported_construct(t, "'" + std::string(t.text) + "' statements");
    if (t.text == "static" || t.text == "const" || t.text == "volatile" || t.text == "extern" || is_type_word(t.text)) {
      if (defines_function()) unsupported_construct(t, "function definitions");
      declaration();
      return;
    }
    call();
  }

  // The one message for C that is not straight-line calls: what it is, and the ways in that take it.
  [[noreturn]] void unsupported_construct(const Token& at, const std::string& what) {
    lex_.fail(at, what + " are not supported in a scene file: give the program as a .c file (fixedlight compare "
                         "prog.c) or record it (fixedlight record -- ./prog)");
  }

  // `[static] TYPE... name (`: a function definition or declaration.
  bool defines_function() {
    for (std::size_t k = 0; k < 16; ++k) {
      const Token& a = lex_.peek(k);
      if (a.kind == Tok::Star) continue;  // `char *name(`
      if (a.kind != Tok::Identifier) return false;
      if (lex_.peek(k + 1).kind == Tok::LParen)
        return k > 0 && !is_type_word(a.text) && a.text != "const" && a.text != "volatile";
    }
    return false;
  }

  // A scalar declaration `TYPE name = ...;`, `TYPE name;` or `TYPE a, b;` after the type words.
  [[noreturn]] void scalar_declaration(const Token& first, const Token& name) {
    unsupported_construct(first, "scalar variables ('" + std::string(name.text) + "')");
  }

  // Window-system calls: the arguments are skipped, balanced, whatever they are.
  bool window_system_call() {
    const Token name = lex_.peek();
    if (!contains(kWindowSystemCalls, name.text) || lex_.peek(1).kind != Tok::LParen) return false;
    lex_.next();
    lex_.next();
    int depth = 0;
    for (;;) {
      const Token t = lex_.peek();
      if (t.kind == Tok::End || t.kind == Tok::Semicolon)
        lex_.fail(t, "expected ')' to close the arguments of " + std::string(name.text) + ", got " + describe(t));
      lex_.next();
      if (t.kind == Tok::LParen || t.kind == Tok::LBracket || t.kind == Tok::LBrace) ++depth;
      if (t.kind == Tok::RParen || t.kind == Tok::RBracket || t.kind == Tok::RBrace) {
        if (depth == 0) break;
        --depth;
      }
    }
    if (!lex_.accept(Tok::Semicolon)) throw ParseError(lex_.after_previous(), "expected ';' after call");
    notes_.add("window-system calls", kWindowSystemWhy, name.text, lex_.where(name));
    return true;
  }

  [[noreturn]] void unknown_statement(const Token& name) {
    // A lexical error right after the name (`café`) is the real problem.
    if (const Token& after = lex_.peek(1); after.kind == Tok::Invalid) lex_.fail(after, std::string(after.text));
    const Token& after = lex_.peek(1);
    const bool assigns = after.kind == Tok::Assign ||
                         (after.kind == Tok::Other && (after.text.ends_with("=") || after.text == "++" ||
                                                       after.text == "--") &&
                          after.text != "==" && after.text != "!=" && after.text != "<=" && after.text != ">=");
    if (arrays_.count(std::string(name.text)) || assigns ||
        (after.kind == Tok::LBracket && !find_header_macro(name.text)))
      unsupported_construct(name, "assignments");
    if (is_header_function(name.text)) {
      std::string message = unsupported_call_message(name.text);
      const std::string close = closest_call(name.text);
      if (!close.empty()) message += " (did you mean " + close + "?)";
      lex_.fail(name, message);
    }
    if (lex_.peek(1).kind == Tok::LParen && !name.text.starts_with("gl"))
      unsupported_construct(name, "calls of functions other than GL's and GLUT's ('" + std::string(name.text) + "')");
    if (lex_.peek(1).kind == Tok::LParen || name.text.starts_with("gl")) {
      std::string message = "unknown function " + std::string(name.text);
      const std::string close = closest_call(name.text);
      if (!close.empty()) message += " (did you mean " + close + "?)";
      lex_.fail(name, message);
    }
    lex_.fail(name, "expected a call or an array declaration, got '" + std::string(name.text) + "'");
  }

  static std::string closest_call(std::string_view wrong) {
    return closest_name(wrong, [](auto&& visit) {
      for (const FnInfo& info : calls()) visit(info.name);
    });
  }

  // ---- calls ----

  void call() {
    if (window_system_call()) return;
    const Token name = lex_.peek();
    const FnInfo* info = find_call(name.text);
    if (!info) unknown_statement(name);
    lex_.next();
    if (!lex_.accept(Tok::LParen)) lex_.fail(lex_.peek(), "expected '(' after " + std::string(info->name));

    // Count the arguments first, so that a missing one is reported as such (as a C compiler does)
    // rather than as the wrong kind of value in the position it shifted to.
    if (const auto written = count_arguments_ahead(); written && *written != info->argc)
      lex_.fail(name, std::string(info->name) + " takes " + plural_args(info->argc) + ", got " +
                          std::to_string(*written));

    Call c;
    c.fn = info->fn;
    c.where = lex_.where(name);
    ArgSite sites[kMaxArgs];
    std::size_t argc = 0;
    if (lex_.peek().kind != Tok::RParen) {
      for (;;) {
        if (argc == info->argc) count_arguments_and_fail(*info, name, argc);
        sites[argc].where = lex_.where(lex_.peek());
        const Token& after = lex_.peek(1);
        if (lex_.peek().kind == Tok::Identifier && (after.kind == Tok::Comma || after.kind == Tok::RParen))
          sites[argc].spelled = lex_.peek().text;
        c.args[argc] = is_pointer(info->params[argc].type) ? pointer_argument(*info, argc)
                                                           : scalar_argument(*info, argc);
        ++argc;
        if (lex_.accept(Tok::Comma)) continue;
        if (lex_.peek().kind == Tok::RParen) break;
        lex_.fail(lex_.peek(), "expected ',' or ')' after argument " + std::to_string(argc) + " of " +
                                   std::string(info->name) + ", got " + describe(lex_.peek()));
      }
    }
    lex_.next();  // ')'
    if (argc != info->argc)
      lex_.fail(name, std::string(info->name) + " takes " + plural_args(info->argc) + ", got " + std::to_string(argc));
    if (!lex_.accept(Tok::Semicolon)) throw ParseError(lex_.after_previous(), "expected ';' after call");
    c.argc = static_cast<uint8_t>(argc);
    record(*info, c, std::span<const ArgSite>(sites, argc));
  }

  // The number of arguments up to the matching ')', looking ahead without consuming; nullopt when
  // the list is malformed or too long to buffer (the argument parser then reports the problem).
  std::optional<std::size_t> count_arguments_ahead() {
    constexpr std::size_t kMaxLookahead = 1024;
    std::size_t commas = 0;
    int depth = 0;
    for (std::size_t k = 0; k < kMaxLookahead; ++k) {
      const Token& t = lex_.peek(k);
      switch (t.kind) {
        case Tok::End:
        case Tok::Semicolon:
        case Tok::Invalid: return std::nullopt;
        case Tok::LParen: case Tok::LBracket: case Tok::LBrace: ++depth; break;
        case Tok::RBracket: case Tok::RBrace: --depth; break;
        case Tok::RParen:
          if (depth == 0) return k == 0 ? 0 : commas + 1;
          --depth;
          break;
        case Tok::Comma:
          if (depth == 0) ++commas;
          break;
        default: break;
      }
    }
    return std::nullopt;
  }

  // Too many arguments: count them all for the message, skipping balanced brackets.
  [[noreturn]] void count_arguments_and_fail(const FnInfo& info, const Token& name, std::size_t parsed) {
    std::size_t count = parsed + 1;
    int depth = 0;
    for (;;) {
      const Token t = lex_.peek();
      if (t.kind == Tok::End || t.kind == Tok::Semicolon) break;
      if (t.kind == Tok::LParen || t.kind == Tok::LBracket || t.kind == Tok::LBrace) ++depth;
      if (t.kind == Tok::RParen || t.kind == Tok::RBracket || t.kind == Tok::RBrace) {
        if (depth == 0) break;
        --depth;
      }
      if (t.kind == Tok::Comma && depth == 0) ++count;
      lex_.next();
    }
    lex_.fail(name, std::string(info.name) + " takes " + plural_args(info.argc) + ", got " + std::to_string(count));
  }

  std::string param_label(const FnInfo& info, std::size_t i) const {
    const ParamInfo& p = info.params[i];
    const std::string_view type = param_spelling(p.type);
    return std::string(info.name) + " argument " + std::to_string(i + 1) + " (" + std::string(type) +
           (type.ends_with('*') ? "" : " ") + std::string(p.name) + ")";
  }

  Arg scalar_argument(const FnInfo& info, std::size_t i) {
    const Token first = lex_.peek();
    if (first.kind == Tok::Identifier && lex_.peek(1).kind != Tok::LBracket) {
      if (auto it = arrays_.find(std::string(first.text)); it != arrays_.end())
        lex_.fail(first, param_label(info, i) + " needs a number, but '" + std::string(first.text) + "' is an array");
    }
    const CValue v = parse_expression(lex_, *this);
    const Param type = info.params[i].type;
    CValue converted;
    try {
      converted = convert(v, param_scalar(type));
    } catch (const EvalError& e) {
      lex_.fail(first, std::string(e.what()) + " in " + param_label(info, i));
    }
    Arg a;
    if (converted.is_integer()) {
      a.kind = Arg::Kind::Integer;
      a.integer = converted.type == CType::UInt ? static_cast<int64_t>(converted.bits) : converted.as_int64();
    } else {
      a.kind = Arg::Kind::Real;
      a.real = static_cast<double>(converted.real);
    }
    return a;
  }

  Arg pointer_argument(const FnInfo& info, std::size_t i) {
    const Token first = lex_.peek();
    std::optional<TypeName> cast;
    if (at_cast(lex_)) {
      lex_.next();
      cast = parse_type_name(lex_);
      if (!lex_.accept(Tok::Star)) lex_.fail(lex_.peek(), "an array argument can only be cast to a pointer type");
      while (lex_.peek().kind == Tok::Identifier && (lex_.peek().text == "const" || lex_.peek().text == "volatile"))
        lex_.next();
      if (!lex_.accept(Tok::RParen)) lex_.fail(lex_.peek(), "expected ')' after the pointer type of a cast");
    }
    const bool address_of = lex_.accept(Tok::Amp);
    const Token name = lex_.peek();
    if (name.kind != Tok::Identifier || !arrays_.count(std::string(name.text))) {
      if (name.kind == Tok::Identifier && !find_header_macro(name.text) && !find_call(name.text) &&
          !is_header_function(name.text)) {
        std::string message = "'" + std::string(name.text) + "' is not declared";
        const std::string close = closest_array(name.text);
        if (!close.empty()) message += " (did you mean '" + close + "'?)";
        message += "; arrays must be declared before they are used";
        lex_.fail(name, message);
      }
      lex_.fail(name, param_label(info, i) + " needs an array, got " + describe(name));
    }
    lex_.next();
    const uint32_t index = arrays_.at(std::string(name.text));
    const ArrayDecl& a = scene_.arrays[index];

    int64_t offset = 0;
    if (address_of) {
      if (!lex_.accept(Tok::LBracket))
        lex_.fail(lex_.peek(), "expected '[' after '&" + std::string(name.text) + "' (write &" +
                                   std::string(name.text) + "[k] or " + std::string(name.text) + ")");
      offset = integer_operand(lex_.peek(), parse_expression(lex_, *this), "array subscript");
      if (!lex_.accept(Tok::RBracket)) lex_.fail(lex_.peek(), "expected ']', got " + describe(lex_.peek()));
    } else {
      if (lex_.peek().kind == Tok::LBracket)
        lex_.fail(name, param_label(info, i) + " needs a pointer, but '" + std::string(name.text) +
                            "[...]' is one element (write &" + std::string(name.text) + "[k])");
      while (lex_.peek().kind == Tok::Plus || lex_.peek().kind == Tok::Minus) {
        const bool minus = lex_.next().kind == Tok::Minus;
        const Token term_token = lex_.peek();
        const int64_t term =
            integer_operand(term_token, parse_expression(lex_, *this, kMultiplicative), "pointer offset");
        if (minus ? __builtin_sub_overflow(offset, term, &offset) : __builtin_add_overflow(offset, term, &offset))
          lex_.fail(term_token, "pointer offset overflows");
      }
    }
    if (offset < 0 || static_cast<uint64_t>(offset) > a.count)
      lex_.fail(name, "offset " + std::to_string(offset) + " is outside " + describe_array(a));
    if (cast && !cast->is_void && element_type_of(cast->scalar) != a.type)
      lex_.fail(first, "casting '" + a.name + "' (" + std::string(element_type_name(a.type)) + "[" +
                           std::to_string(a.count) + "]) to '" + cast->spelling +
                           " *' would reinterpret its bytes; pass an array of the right type");
    Arg arg;
    arg.kind = Arg::Kind::Array;
    arg.array = index;
    arg.offset = static_cast<uint32_t>(offset);
    return arg;
  }

  int64_t integer_operand(const Token& at, const CValue& v, std::string_view what) const {
    if (!v.is_integer()) lex_.fail(at, std::string(what) + " is not an integer (it has type " + std::string(ctype_name(v.type)) + ")");
    if (v.type == CType::ULong && static_cast<int64_t>(v.bits) < 0) lex_.fail(at, std::string(what) + " is out of range");
    return v.as_int64();
  }

  std::string closest_array(std::string_view wrong) const {
    return closest_name(wrong, [&](auto&& visit) {
      for (const ArrayDecl& a : scene_.arrays) visit(a.name);
    });
  }

  // ---- recording and scene-level rules ----

  void record(const FnInfo& info, Call& c, std::span<const ArgSite> sites) {
    if (info.flags & kGlutInit) {
      glut_init(info, c, sites);
      return;
    }
    if (info.flags & kGlu) {
      glu_call(c);
      return;
    }
    if (!first_gl_call_) {
      first_gl_call_ = c.where;
      first_gl_call_name_ = info.name;
    }
    checker_.check(info, c, sites);
    charge(sizeof(Call), c.where, "its calls");
    scene_.calls.push_back(c);
    note_unmodelled(info, c);
    tracker_.call(info, c);
    if (info.flags & kDraws) drawn_since_frame_end_ = true;
    if (c.fn == Fn::Begin && !open_begin_ && c.args[0].integer >= 0 && c.args[0].integer <= 9 /* GL_POLYGON */)
      open_begin_ = c.where;
    else if (c.fn == Fn::End)
      open_begin_.reset();
    if (ends_frame(info) && open_begin_)
      notes_.add("frames that end inside glBegin/glEnd", kFrameInsideBeginWhy, info.name, c.where);
    if (ends_frame(info)) {
      // glFlush or glFinish right before (a program's own glFlush before glutSwapBuffers, or a
      // single-buffered freeglut's glutSwapBuffers, which is a glFlush): the same frame.
      const bool right_after_flush = scene_.calls.size() >= 2 && !scene_.frame_ends.empty() &&
                                     scene_.frame_ends.back() == scene_.calls.size() - 1 &&
                                     (scene_.calls[scene_.calls.size() - 2].fn == Fn::Flush ||
                                      scene_.calls[scene_.calls.size() - 2].fn == Fn::Finish);
      if (right_after_flush) {
        scene_.frame_ends.back() = scene_.calls.size();
      } else {
        charge(frame_bytes(), c.where, "the frames a comparison keeps");
        scene_.frame_ends.push_back(scene_.calls.size());
        tracker_.end_frame();
      }
      drawn_since_frame_end_ = false;
    }
  }

  // GLU's viewing calls, as the GL calls GLU 9.0.2 makes (glu_matrices.h): each recorded at the
  // GLU call's place, so that errors and notes point at it.
  void glu_call(const Call& glu) {
    const auto r = [&](int i) { return glu.args[i].real; };
    switch (glu.fn) {
      case Fn::gluPerspective:
        if (const auto m = glu_perspective_matrix(r(0), r(1), r(2), r(3))) emit_matrix(glu, Fn::MultMatrixd, *m);
        return;
      case Fn::gluLookAt: {
        emit_matrix(glu, Fn::MultMatrixf, glu_look_at_matrix(r(0), r(1), r(2), r(3), r(4), r(5), r(6), r(7), r(8)));
        emit(glu, Fn::Translated, {-r(0), -r(1), -r(2)});
        return;
      }
      case Fn::gluOrtho2D: emit(glu, Fn::Ortho, {r(0), r(1), r(2), r(3), -1.0, 1.0}); return;
      default: return;
    }
  }
  void emit(const Call& at, Fn fn, std::initializer_list<double> reals) {
    Call c;
    c.fn = fn;
    c.where = at.where;
    for (double v : reals) {
      c.args[c.argc].kind = Arg::Kind::Real;
      c.args[c.argc++].real = v;
    }
    emit_call(c);
  }
  template <class T>
  void emit_matrix(const Call& at, Fn fn, const std::array<T, 16>& m) {
    ArrayDecl d;
    d.name = std::string(fn_name(at.fn)) + "'s matrix";
    d.type = std::is_same_v<T, float> ? ElementType::Float : ElementType::Double;
    d.count = 16;
    d.storage.resize(sizeof m);
    std::memcpy(d.storage.data(), m.data(), sizeof m);
    d.where = at.where;
    total_array_bytes_ += d.storage.size();
    Call c;
    c.fn = fn;
    c.where = at.where;
    c.argc = 1;
    c.args[0].kind = Arg::Kind::Array;
    c.args[0].array = static_cast<uint32_t>(scene_.arrays.size());
    scene_.arrays.push_back(std::move(d));
    emit_call(c);
  }
  void emit_call(Call& c) {
    ArgSite sites[kMaxArgs];
    for (ArgSite& s : sites) s.where = c.where;
    record(call_info(c.fn), c, std::span<const ArgSite>(sites, c.argc));
  }

  // Frames end at glutSwapBuffers; at glFlush and glFinish only in a single-buffered window (in a
  // double-buffered one they show nothing).
  bool ends_frame(const FnInfo& info) const {
    if (!(info.flags & kEndsFrame)) return false;
    return info.fn == Fn::glutSwapBuffers || !(scene_.display_mode & kGlutDouble);
  }

  void note_unmodelled(const FnInfo& info, const Call& c) {
    if (info.fn == Fn::Clear && (c.args[0].integer & (kStencilBufferBit | kAccumBufferBit)) &&
        classify(Domain::ClearMask, c.args[0].integer).support == Support::Accepted)
      notes_.add("stencil and accumulation clears", kStencilAccumClearWhy,
                 (c.args[0].integer & kStencilBufferBit) ? "GL_STENCIL_BUFFER_BIT" : "GL_ACCUM_BUFFER_BIT", c.where);
    if (is_modelled(c)) return;
    if (info.flags & kUnmodelled) {
      const Unmodelled& u = unmodelled_call(info.fn);
      notes_.add(u.kind, u.why, info.name, c.where);
      return;
    }
    const auto value = static_cast<uint32_t>(c.args[0].integer);
    const bool client = info.fn == Fn::EnableClientState || info.fn == Fn::DisableClientState;
    const Classification k = classify(client ? Domain::ClientState : Domain::Capability, value);
    const Unmodelled& u = client ? unmodelled_client_state(value) : unmodelled_capability(value);
    notes_.add(u.kind, u.why, k.name, c.where);
  }

  void glut_init(const FnInfo& info, const Call& c, std::span<const ArgSite> sites) {
    std::optional<SourceLocation>& seen = info.fn == Fn::glutInitWindowSize ? window_size_at_ : display_mode_at_;
    if (seen) throw ParseError(c.where, std::string(info.name) + " is called twice (first at " + seen->str() + ")");
    if (first_gl_call_)
      throw ParseError(c.where, std::string(info.name) + " must come before any GL call (the first is " +
                                    std::string(first_gl_call_name_) + " at " + first_gl_call_->str() + ")");
    seen = c.where;
    if (info.fn == Fn::glutInitWindowSize) {
      for (std::size_t i = 0; i < 2; ++i) {
        const int64_t v = c.args[i].integer;
        if (v < 1 || v > int64_t{kMaxWindowSize})
          throw ParseError(sites[i].where, "window " + std::string(info.params[i].name) + " " + std::to_string(v) +
                                               " is out of range (1 to " + std::to_string(kMaxWindowSize) + ")");
      }
      scene_.window_width = static_cast<int>(c.args[0].integer);
      scene_.window_height = static_cast<int>(c.args[1].integer);
      return;
    }
    const auto mode = static_cast<uint32_t>(c.args[0].integer);
    for (const EnumName& n : kGlutDisplayModesNotModelled)
      if (mode & n.value)
        throw ParseError(sites[0].where, "glutInitDisplayMode: " + std::string(n.name) +
                                             " is not modelled by fixedlight (" + std::string(kDisplayModesNote) + ")");
    uint32_t accepted = 0;
    for (const EnumName& n : kGlutDisplayModesAccepted)
      if (mode & n.value) {
        notes_.add("window format", kDisplayModesAcceptedWhy, n.name, c.where);
        accepted |= n.value;
      }
    if (const uint32_t unknown = mode & ~(kGlutDisplayModesModelled | accepted)) {
      char bits[16];
      std::snprintf(bits, sizeof bits, "0x%X", unknown);
      throw ParseError(sites[0].where, "glutInitDisplayMode: display mode bits " + std::string(bits) +
                                           " are not modelled by fixedlight (" + std::string(kDisplayModesNote) + ")");
    }
    scene_.display_mode = mode;
  }

  // ---- declarations ----

  void declaration() {
    const Token first = lex_.peek();
    bool is_static = false;
    TypeSpecifier spec;
    while (lex_.peek().kind == Tok::Identifier) {
      const Token w = lex_.peek();
      if (w.text == "static") {
        if (is_static) lex_.fail(w, "duplicate 'static'");
        is_static = true;
      } else if (w.text == "const" || w.text == "volatile") {
        // Qualifiers do not change what the array holds.
      } else if (is_type_word(w.text)) {
        const Tok after = lex_.peek(1).kind;
        if (!spec.empty() && (after == Tok::LBracket || after == Tok::Assign)) break;  // `GLfloat float[]`: the name
        spec.add(w.text);
      } else {
        break;
      }
      lex_.next();
    }
    if (spec.empty()) lex_.fail(lex_.peek(), "expected a type name, got " + describe(lex_.peek()));
    const auto type = spec.resolve();
    if (!type) lex_.fail(first, "'" + spec.spelling() + "' is not a valid C type");
    if (type->is_void) lex_.fail(first, "arrays of void are not allowed");
    const auto element = element_type_of(type->scalar);
    if (!element)
      lex_.fail(first, "arrays of " + std::string(scalar_name(type->scalar)) +
                           " are not supported (no GL call of the scene language reads them)");
    for (;;) {
      declarator(*element, is_static);
      if (!lex_.accept(Tok::Comma)) break;
    }
    if (!lex_.accept(Tok::Semicolon))
      throw ParseError(lex_.after_previous(), "expected ';' after the declaration of '" + scene_.arrays.back().name + "'");
  }

  void check_new_array_name(const Token& name) const {
    const std::string n(name.text);
    if (contains(kCKeywords, name.text)) lex_.fail(name, "'" + n + "' is a C keyword and cannot name an array");
    if (is_type_word(name.text)) lex_.fail(name, "'" + n + "' is a type name and cannot name an array");
    if (find_call(name.text) || is_header_function(name.text))
      lex_.fail(name, "'" + n + "' is the name of a GL/GLUT function and cannot name an array");
    if (find_header_macro(name.text))
      lex_.fail(name, "'" + n + "' is a macro of <GL/gl.h> or <GL/glut.h> and cannot name an array");
    if (contains(kStdlibMacros, name.text))
      lex_.fail(name, "'" + n + "' is a macro of <stdlib.h> (included by <GL/glut.h>) and cannot name an array");
    if (n.starts_with("__") || (n.size() >= 2 && n[0] == '_' && n[1] >= 'A' && n[1] <= 'Z'))
      lex_.fail(name, "'" + n + "' is a reserved identifier in C");
    if (auto it = arrays_.find(n); it != arrays_.end())
      lex_.fail(name, "redefinition of '" + n + "' (first declared at " + scene_.arrays[it->second].where.str() + ")");
  }

  void declarator(ElementType type, bool is_static) {
    if (lex_.peek().kind == Tok::Star)
      lex_.fail(lex_.peek(), "pointer variables are not supported: declare an array, TYPE name[] = { ... }");
    const Token name = lex_.peek();
    if (name.kind != Tok::Identifier) lex_.fail(name, "expected a name after the type, got " + describe(name));
    check_new_array_name(name);
    lex_.next();
    const std::string n(name.text);
    if (lex_.peek().kind == Tok::LParen) unsupported_construct(name, "function declarations");
    if (lex_.peek().kind == Tok::Assign || lex_.peek().kind == Tok::Semicolon || lex_.peek().kind == Tok::Comma)
      scalar_declaration(name, name);
    if (!lex_.accept(Tok::LBracket))
      lex_.fail(lex_.peek(), "expected '[' after '" + n + "' (only array declarations are supported)");

    const std::size_t es = element_size(type);
    std::optional<std::size_t> size;
    if (!lex_.accept(Tok::RBracket)) {
      const Token size_token = lex_.peek();
      constant_only_ = true;
      const CValue s = parse_expression(lex_, *this);
      constant_only_ = false;
      if (!s.is_integer())
        lex_.fail(size_token, "size of array '" + n + "' has non-integer type " + std::string(ctype_name(s.type)));
      if (s.is_signed_integer() ? s.as_int64() <= 0 : s.bits == 0)
        lex_.fail(size_token, "size of array '" + n + "' must be positive, got " + s.str());
      if (s.value() > static_cast<long double>(limits_.max_array_elements))
        lex_.fail(size_token, "array '" + n + "' of " + s.str() + " elements is larger than the limit of " +
                                  count_text(limits_.max_array_elements) + " elements");
      size = static_cast<std::size_t>(s.bits);
      if (total_array_bytes_ + *size * es > limits_.max_total_array_bytes)
        lex_.fail(size_token, "array '" + n + "' takes the arrays of this scene above " + size_text(limits_.max_total_array_bytes) + " in total");
      if (!lex_.accept(Tok::RBracket)) lex_.fail(lex_.peek(), "expected ']', got " + describe(lex_.peek()));
    }
    if (lex_.peek().kind == Tok::LBracket) lex_.fail(lex_.peek(), "multi-dimensional arrays are not supported");
    if (!lex_.accept(Tok::Assign))
      lex_.fail(lex_.peek(), "array '" + n + "' needs an initialiser: expected '=', got " + describe(lex_.peek()));
    if (!lex_.accept(Tok::LBrace))
      lex_.fail(lex_.peek(), "expected '{' to start the initialiser of '" + n + "', got " + describe(lex_.peek()));
    if (lex_.peek().kind == Tok::RBrace)
      lex_.fail(lex_.peek(), "empty initialiser for '" + n + "' (C99 needs at least one value)");

    ArrayDecl decl;
    decl.name = n;
    decl.type = type;
    decl.where = lex_.where(name);
    if (size) decl.storage.reserve(*size * es);
    const std::size_t limit = size.value_or(limits_.max_array_elements);
    std::size_t count = 0;
    constant_only_ = is_static;  // a static array's initialisers must be constant expressions
    for (;;) {
      const Token t = lex_.peek();
      if (t.kind == Tok::LBrace) lex_.fail(t, "nested braces are not supported in array initialisers");
      if (count == limit) {
        if (size) lex_.fail(t, "too many initialisers for '" + n + "[" + std::to_string(*size) + "]'");
        lex_.fail(t, "array '" + n + "' has more than the limit of " + count_text(limits_.max_array_elements) +
                         " elements");
      }
      if (!size && total_array_bytes_ + (count + 1) * es > limits_.max_total_array_bytes)
        lex_.fail(t, "array '" + n + "' takes the arrays of this scene above " + size_text(limits_.max_total_array_bytes) + " in total");
      const CValue v = parse_expression(lex_, *this);
      CValue converted;
      try {
        converted = convert(v, scalar_of(type));
      } catch (const EvalError& e) {
        lex_.fail(t, std::string(e.what()) + " in the initialiser of '" + n + "'");
      }
      append_element(decl.storage, type, converted);
      ++count;
      if (!lex_.accept(Tok::Comma)) break;
      if (lex_.peek().kind == Tok::RBrace) break;  // a trailing comma
    }
    constant_only_ = false;
    if (!lex_.accept(Tok::RBrace))
      lex_.fail(lex_.peek(), "expected ',' or '}' in the initialiser of '" + n + "', got " + describe(lex_.peek()));
    decl.count = size.value_or(count);
    decl.storage.resize(decl.count * es);  // fewer initialisers than the size: the rest is zero, as in C
    total_array_bytes_ += decl.storage.size();
    arrays_.emplace(n, static_cast<uint32_t>(scene_.arrays.size()));
    scene_.arrays.push_back(std::move(decl));
  }

  Lexer lex_;
  Scene scene_;
  CallChecker checker_;
  ComparabilityTracker tracker_;
  NoteCollector notes_;
  const ParseLimits limits_;
  std::unordered_map<std::string, uint32_t> arrays_;
  std::size_t total_array_bytes_ = 0;
  std::size_t scene_bytes_ = 0;  // counted against ParseLimits::max_scene_bytes

  // A frame as a comparison keeps it: the engine's and the reference's RGBA8 colour and 32-bit
  // depth, at the window size in force.
  std::size_t frame_bytes() const {
    return detail::kFrameBytesPerPixel * static_cast<std::size_t>(std::max(scene_.window_width, 1)) *
           static_cast<std::size_t>(std::max(scene_.window_height, 1));
  }
  void charge(std::size_t bytes, const SourceLocation& where, const char* what) {
    scene_bytes_ += bytes;
    if (scene_bytes_ > limits_.max_scene_bytes)
      throw ParseError(where, std::string("the scene takes more than ") + size_text(limits_.max_scene_bytes) +
                                  " of memory here (" + what + "; " + std::to_string(scene_.calls.size()) + " calls, " +
                                  std::to_string(scene_.frame_ends.size()) + " frames so far)");
  }
  bool constant_only_ = false;  // in an array size or a static initialiser: array elements are not constants
  bool drawn_since_frame_end_ = false;
  std::optional<SourceLocation> open_begin_;  // the glBegin of the primitive open now
  std::optional<SourceLocation> first_gl_call_;
  std::string_view first_gl_call_name_;
  std::optional<SourceLocation> window_size_at_, display_mode_at_;
};

CValue Parser::value_of(const Token& name, Lexer& lex) {
  const std::string n(name.text);
  if (auto it = arrays_.find(n); it != arrays_.end()) {
    const ArrayDecl& a = scene_.arrays[it->second];
    if (lex.peek().kind != Tok::LBracket)
      lex.fail(name, "'" + n + "' is an array, not a number (write " + n + "[k] for one element)");
    if (constant_only_)
      lex.fail(name, "'" + n + "[...]' is not a constant expression (an array size or a static array's initialiser "
                     "must be constant)");
    lex.next();
    const Token index_token = lex.peek();
    const int64_t index = integer_operand(index_token, parse_expression(lex, *this), "array subscript");
    if (!lex.accept(Tok::RBracket)) lex.fail(lex.peek(), "expected ']', got " + describe(lex.peek()));
    if (index < 0 || static_cast<uint64_t>(index) >= a.count)
      lex.fail(index_token, "index " + std::to_string(index) + " is outside " + describe_array(a));
    return element_value(a, static_cast<std::size_t>(index));
  }
  if (const HeaderMacro* m = find_header_macro(name.text)) {
    if (m->value.empty()) lex.fail(name, "'" + n + "' is not a numeric constant");
    // The replacement is one literal, possibly negated ("-2"); unary minus binds tighter than any
    // binary operator, so using it as a value is the same as C's textual expansion.
    const bool negative = m->value.starts_with('-');
    try {
      const CValue v = parse_number(negative ? m->value.substr(1) : m->value);
      return negative ? apply(UnOp::Minus, v) : v;
    } catch (const EvalError& e) {
      lex.fail(name, "'" + n + "' expands to " + std::string(m->value) + ": " + e.what());
    }
  }
  if (find_call(name.text) || is_header_function(name.text))
    lex.fail(name, n + " is a function, not a value");
  std::string close = closest_macro(name.text);
  const std::string close_array = closest_array(name.text);
  if (!close_array.empty() &&
      (close.empty() || edit_distance(name.text, close_array) < edit_distance(name.text, close)))
    close = close_array;
  const bool gl_spelling = n.starts_with("GL_") || n.starts_with("GLU_") || n.starts_with("GLUT_");
  if (!gl_spelling && close.empty())
    // Most likely a variable of the program the scene was pasted from.
    lex.fail(name, "unknown name " + n + (close.empty() ? "" : " (did you mean " + close + "?)") +
                       ": a scene file knows the GL, GLU and GLUT constants and its own arrays, not a program's "
                       "variables: give the program as a .c file (fixedlight compare prog.c) or record it "
                       "(fixedlight record -- ./prog)");
  lex.fail(name, "unknown name " + n + (close.empty() ? "" : " (did you mean " + close + "?)"));
}

}  // namespace
}  // namespace detail

namespace detail {
Scene parse_scene(std::string_view text, const std::string& path, const ParseLimits& limits) {
  auto file = std::make_shared<const std::string>(path);
  if (text.size() > limits.max_file_bytes)
    throw ParseError(SourceLocation{file, 0, 0}, "file is larger than the limit of " + size_text(limits.max_file_bytes) +
                                                     " (" + std::to_string(text.size()) + " bytes)");
  return Parser(text, file, limits).run(path);
}
}  // namespace detail

std::string unsupported_call_message(std::string_view name) {
  return std::string(name) + " is not supported by fixedlight";
}

Scene parse_scene(std::string_view text, const std::string& path) {
  return detail::parse_scene(text, path, detail::ParseLimits{});
}

Scene load_scene(const std::filesystem::path& path) {
  const auto file = std::make_shared<const std::string>(path.string());
  const std::size_t limit = detail::ParseLimits{}.max_file_bytes;
  const auto too_large = [&](const std::string& size) {
    return ParseError(SourceLocation{file, 0, 0},
                      "file is larger than the limit of " + detail::size_text(limit) + " (" + size + ")");
  };
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec) throw ParseError(SourceLocation{file, 0, 0}, "cannot read the file: " + ec.message());
  if (std::filesystem::is_directory(st)) throw ParseError(SourceLocation{file, 0, 0}, "is a folder, not a scene file");
  // A FIFO would block until something writes to it, outside every time limit; a device never
  // ends (/dev/zero) or is empty: a scene is read from a regular file (/proc's are, though they
  // say size 0).
  if (!std::filesystem::is_regular_file(st))
    throw ParseError(SourceLocation{file, 0, 0},
                     std::string("is not a regular file (") +
                         (std::filesystem::is_fifo(st)       ? "a FIFO"
                          : std::filesystem::is_socket(st)   ? "a socket"
                          : std::filesystem::is_character_file(st) || std::filesystem::is_block_file(st) ? "a device"
                                                                : "not a file") +
                         "): scenes are read from regular files; write it to one first");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > limit) throw too_large(std::to_string(size) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(SourceLocation{file, 0, 0}, std::string("cannot read the file: ") + std::strerror(errno));
  // Read to the end whatever the size says (a file in /proc says 0, a pipe has none), never
  // past the limit.
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > limit) throw too_large("more than " + std::to_string(limit) + " bytes read");
  }
  if (in.bad()) throw ParseError(SourceLocation{file, 0, 0}, "cannot read the file");
  return parse_scene(text, path.string());
}

}  // namespace fl::scenes
