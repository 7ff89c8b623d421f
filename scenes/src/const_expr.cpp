#include "const_expr.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>
#include <type_traits>

#include "fixedlight/scenes/parser.h"

namespace fl::scenes::detail {

std::string_view ctype_name(CType t) {
  switch (t) {
    case CType::Int: return "int";
    case CType::UInt: return "unsigned int";
    case CType::Long: return "long";
    case CType::ULong: return "unsigned long";
    case CType::Float: return "float";
    case CType::Double: return "double";
    case CType::LongDouble: return "long double";
  }
  return "?";
}

std::string_view scalar_name(Scalar s) {
  switch (s) {
    case Scalar::SChar: return "signed char";
    case Scalar::UChar: return "unsigned char";
    case Scalar::Short: return "short";
    case Scalar::UShort: return "unsigned short";
    case Scalar::Int: return "int";
    case Scalar::UInt: return "unsigned int";
    case Scalar::Long: return "long";
    case Scalar::ULong: return "unsigned long";
    case Scalar::Float: return "float";
    case Scalar::Double: return "double";
    case Scalar::LongDouble: return "long double";
  }
  return "?";
}

CValue CValue::integer(CType t, uint64_t raw) {
  CValue v;
  v.type = t;
  switch (t) {
    case CType::Int: v.bits = static_cast<uint64_t>(int64_t{static_cast<int32_t>(static_cast<uint32_t>(raw))}); break;
    case CType::UInt: v.bits = raw & 0xFFFFFFFFu; break;
    default: v.bits = raw; break;
  }
  return v;
}

CValue CValue::floating(CType t, long double value) {
  CValue v;
  v.type = t;
  v.real = value;
  return v;
}

long double CValue::value() const {
  if (!is_integer()) return real;
  return is_signed_integer() ? static_cast<long double>(as_int64()) : static_cast<long double>(bits);
}

std::string CValue::str() const {
  char buf[64];
  std::to_chars_result r{};
  switch (type) {
    case CType::Int:
    case CType::Long: r = std::to_chars(buf, buf + sizeof buf, as_int64()); break;
    case CType::UInt:
    case CType::ULong: r = std::to_chars(buf, buf + sizeof buf, bits); break;
    case CType::Float: r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(real)); break;
    case CType::Double: r = std::to_chars(buf, buf + sizeof buf, static_cast<double>(real)); break;
    case CType::LongDouble: r = std::to_chars(buf, buf + sizeof buf, real); break;
  }
  return std::string(buf, r.ptr);
}

// ---- literals ----

namespace {

bool is_hex_digit(char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}
int digit_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return c - 'A' + 10;
}

template <class T>
CValue parse_floating(std::string_view digits, std::chars_format format, CType type, std::string_view text) {
  T value{};
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value, format);
  if (ptr != digits.data() + digits.size() || (ec != std::errc{} && ec != std::errc::result_out_of_range))
    throw EvalError("invalid floating constant '" + std::string(text) + "'");
  // Overflow to infinity, or underflow of a non-zero constant to zero: GCC only warns, but the
  // value is not what was written.
  if (ec == std::errc::result_out_of_range || !std::isfinite(value))
    throw EvalError("floating constant '" + std::string(text) + "' is out of range for " +
                    std::string(ctype_name(type)));
  return CValue::floating(type, static_cast<long double>(value));
}

CValue parse_float_literal(std::string_view text, bool hex) {
  std::string_view body = text;
  CType type = CType::Double;
  if (!body.empty() && (body.back() == 'f' || body.back() == 'F')) {
    type = CType::Float;
    body.remove_suffix(1);
  } else if (!body.empty() && (body.back() == 'l' || body.back() == 'L')) {
    type = CType::LongDouble;
    body.remove_suffix(1);
  }
  std::chars_format format = std::chars_format::general;
  if (hex) {
    body.remove_prefix(2);
    format = std::chars_format::hex;
    if (body.find_first_of("pP") == std::string_view::npos)
      throw EvalError("hexadecimal floating constant '" + std::string(text) + "' needs a 'p' exponent");
  }
  // from_chars accepts things C does not ("inf", a leading sign): only digits, '.', exponents here.
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    const bool exponent_sign = (c == '+' || c == '-') && i > 0 &&
                               (hex ? (body[i - 1] == 'p' || body[i - 1] == 'P')
                                    : (body[i - 1] == 'e' || body[i - 1] == 'E'));
    const bool ok = c == '.' || exponent_sign || (hex ? is_hex_digit(c) || c == 'p' || c == 'P'
                                                      : (c >= '0' && c <= '9') || c == 'e' || c == 'E');
    if (!ok) throw EvalError("invalid floating constant '" + std::string(text) + "'");
  }
  switch (type) {
    case CType::Float: return parse_floating<float>(body, format, type, text);
    case CType::LongDouble: return parse_floating<long double>(body, format, type, text);
    default: return parse_floating<double>(body, format, type, text);
  }
}

CValue parse_integer_literal(std::string_view text) {
  int base = 10;
  std::size_t i = 0;
  if (text.size() >= 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    base = 16;
    i = 2;
  } else if (text[0] == '0') {
    base = 8;
  }
  const std::size_t digits_begin = i;
  uint64_t value = 0;
  bool too_large = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    const bool digit = base == 16 ? is_hex_digit(c) : (c >= '0' && c <= '9');
    if (!digit) break;
    const int d = digit_value(c);
    if (d >= base) throw EvalError("invalid digit '" + std::string(1, c) + "' in octal constant '" + std::string(text) + "'");
    if (value > (std::numeric_limits<uint64_t>::max() - static_cast<uint64_t>(d)) / static_cast<uint64_t>(base))
      too_large = true;
    value = value * static_cast<uint64_t>(base) + static_cast<uint64_t>(d);
  }
  if (base == 16 && i == digits_begin) throw EvalError("invalid hexadecimal constant '" + std::string(text) + "'");

  // Suffix: u, l, ll in either order and case (but not "lL").
  const std::string_view suffix = text.substr(i);
  bool is_unsigned = false;
  int longs = 0;
  std::string_view rest = suffix;
  const auto take_u = [&] {
    if (!rest.empty() && (rest[0] == 'u' || rest[0] == 'U')) {
      is_unsigned = true;
      rest.remove_prefix(1);
      return true;
    }
    return false;
  };
  const auto take_l = [&] {
    if (rest.size() >= 2 && ((rest[0] == 'l' && rest[1] == 'l') || (rest[0] == 'L' && rest[1] == 'L'))) {
      longs = 2;
      rest.remove_prefix(2);
      return true;
    }
    if (!rest.empty() && (rest[0] == 'l' || rest[0] == 'L')) {
      longs = 1;
      rest.remove_prefix(1);
      return true;
    }
    return false;
  };
  if (take_u()) take_l();
  else if (take_l()) take_u();
  if (!rest.empty())
    throw EvalError("invalid suffix '" + std::string(suffix) + "' on integer constant '" + std::string(text) + "'");
  if (too_large) throw EvalError("integer constant '" + std::string(text) + "' is too large for any C integer type");

  // C99 6.4.4.1: the first type of the list that can represent the value (long == long long here).
  const bool fits_int = value <= 0x7FFFFFFFu, fits_uint = value <= 0xFFFFFFFFu,
             fits_long = value <= 0x7FFFFFFFFFFFFFFFu;
  const bool decimal = base == 10;
  if (is_unsigned) {
    if (longs == 0 && fits_uint) return CValue::integer(CType::UInt, value);
    return CValue::integer(CType::ULong, value);
  }
  if (longs == 0 && fits_int) return CValue::integer(CType::Int, value);
  if (longs == 0 && !decimal && fits_uint) return CValue::integer(CType::UInt, value);
  if (fits_long) return CValue::integer(CType::Long, value);
  if (!decimal) return CValue::integer(CType::ULong, value);
  throw EvalError("integer constant '" + std::string(text) + "' is too large for long long (add a 'u' suffix)");
}

}  // namespace

CValue parse_number(std::string_view text) {
  const bool hex = text.size() >= 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const bool floating = hex ? text.find_first_of(".pP") != std::string_view::npos
                            : text.find_first_of(".eE") != std::string_view::npos;
  return floating ? parse_float_literal(text, hex) : parse_integer_literal(text);
}

// ---- arithmetic ----

namespace {

bool is_unsigned(CType t) { return t == CType::UInt || t == CType::ULong; }
int rank(CType t) { return t == CType::Int || t == CType::UInt ? 1 : 2; }

// C's usual arithmetic conversions.
CType common_type(CType a, CType b) {
  if (a == CType::LongDouble || b == CType::LongDouble) return CType::LongDouble;
  if (a == CType::Double || b == CType::Double) return CType::Double;
  if (a == CType::Float || b == CType::Float) return CType::Float;
  if (a == b) return a;
  if (is_unsigned(a) == is_unsigned(b)) return rank(a) >= rank(b) ? a : b;
  const CType u = is_unsigned(a) ? a : b, s = is_unsigned(a) ? b : a;
  if (rank(u) >= rank(s)) return u;
  return s;  // long can represent every unsigned int
}

template <class T>
void check_finite(T r, CType t) {
  if (!std::isfinite(r))
    throw EvalError("floating-point overflow in an expression of type " + std::string(ctype_name(t)));
}

// An arithmetic conversion between promoted types (integer→floating, floating→floating, integer→integer).
CValue to_ctype(const CValue& v, CType t) {
  if (v.type == t) return v;
  if (t <= CType::ULong) {
    if (!v.is_integer()) throw EvalError("internal: floating to integer in usual conversions");
    return CValue::integer(t, v.bits);
  }
  const auto from = [&]<class F>(F) -> F {
    if (v.is_integer()) return v.is_signed_integer() ? static_cast<F>(v.as_int64()) : static_cast<F>(v.bits);
    return static_cast<F>(v.real);
  };
  switch (t) {
    case CType::Float: {
      const float f = from(0.0f);
      check_finite(f, t);
      return CValue::floating(t, f);
    }
    case CType::Double: {
      const double d = from(0.0);
      check_finite(d, t);
      return CValue::floating(t, d);
    }
    default: return CValue::floating(t, from(0.0L));
  }
}

template <class T>
T get(const CValue& v) {
  if constexpr (std::is_floating_point_v<T>) return static_cast<T>(v.real);
  else return static_cast<T>(v.bits);
}

template <class T>
CValue make(CType t, T value) {
  if constexpr (std::is_floating_point_v<T>) return CValue::floating(t, value);
  else if constexpr (std::is_signed_v<T>) return CValue::integer(t, static_cast<uint64_t>(int64_t{value}));
  else return CValue::integer(t, uint64_t{value});
}

[[noreturn]] void overflow(CType t) {
  throw EvalError("integer overflow in an expression of type " + std::string(ctype_name(t)));
}

template <class T>
CValue arith(BinOp op, T x, T y, CType t) {
  if constexpr (std::is_floating_point_v<T>) {
    T r{};
    switch (op) {
      case BinOp::Add: r = x + y; break;
      case BinOp::Sub: r = x - y; break;
      case BinOp::Mul: r = x * y; break;
      case BinOp::Div:
        if (y == 0) throw EvalError("division by zero");
        r = x / y;
        break;
      default: throw EvalError("internal: bad floating operator");
    }
    check_finite(r, t);
    return make(t, r);
  } else {
    T r{};
    switch (op) {
      case BinOp::Add:
        if constexpr (std::is_signed_v<T>) {
          if (__builtin_add_overflow(x, y, &r)) overflow(t);
        } else {
          r = static_cast<T>(x + y);
        }
        break;
      case BinOp::Sub:
        if constexpr (std::is_signed_v<T>) {
          if (__builtin_sub_overflow(x, y, &r)) overflow(t);
        } else {
          r = static_cast<T>(x - y);
        }
        break;
      case BinOp::Mul:
        if constexpr (std::is_signed_v<T>) {
          if (__builtin_mul_overflow(x, y, &r)) overflow(t);
        } else {
          r = static_cast<T>(x * y);
        }
        break;
      case BinOp::Div:
      case BinOp::Mod:
        if (y == 0) throw EvalError(op == BinOp::Div ? "division by zero" : "remainder by zero");
        if constexpr (std::is_signed_v<T>) {
          if (x == std::numeric_limits<T>::min() && y == -1) overflow(t);
        }
        r = op == BinOp::Div ? static_cast<T>(x / y) : static_cast<T>(x % y);
        break;
      case BinOp::And: r = static_cast<T>(x & y); break;
      case BinOp::Xor: r = static_cast<T>(x ^ y); break;
      case BinOp::Or: r = static_cast<T>(x | y); break;
      default: throw EvalError("internal: bad integer operator");
    }
    return make(t, r);
  }
}

template <class T>
CValue shift(BinOp op, T x, const CValue& count, CType t) {
  constexpr int width = static_cast<int>(sizeof(T) * 8);
  if ((count.is_signed_integer() && count.as_int64() < 0) || count.value() >= width)
    throw EvalError("shift count " + count.str() + " is out of range for " + std::string(ctype_name(t)));
  const int n = static_cast<int>(count.bits);
  if (op == BinOp::Shr) return make(t, static_cast<T>(x >> n));  // negative: arithmetic, as GCC defines it
  if constexpr (std::is_signed_v<T>) {
    if (x < 0) throw EvalError("left shift of negative value " + std::to_string(x));
    if (n > 0 && x > (std::numeric_limits<T>::max() >> n))
      throw EvalError("left shift of " + std::to_string(x) + " by " + std::to_string(n) + " overflows " +
                      std::string(ctype_name(t)));
  }
  return make(t, static_cast<T>(x << n));
}

const char* op_spelling(BinOp op) {
  switch (op) {
    case BinOp::Mul: return "*";
    case BinOp::Div: return "/";
    case BinOp::Mod: return "%";
    case BinOp::Add: return "+";
    case BinOp::Sub: return "-";
    case BinOp::Shl: return "<<";
    case BinOp::Shr: return ">>";
    case BinOp::And: return "&";
    case BinOp::Xor: return "^";
    case BinOp::Or: return "|";
  }
  return "?";
}

}  // namespace

CValue apply(BinOp op, const CValue& a, const CValue& b) {
  const bool integer_only = op == BinOp::Mod || op == BinOp::Shl || op == BinOp::Shr || op == BinOp::And ||
                            op == BinOp::Xor || op == BinOp::Or;
  if (integer_only && (!a.is_integer() || !b.is_integer()))
    throw EvalError(std::string("invalid operands to binary ") + op_spelling(op) + " (have '" +
                    std::string(ctype_name(a.type)) + "' and '" + std::string(ctype_name(b.type)) + "')");
  if (op == BinOp::Shl || op == BinOp::Shr) {
    switch (a.type) {
      case CType::Int: return shift(op, get<int32_t>(a), b, a.type);
      case CType::UInt: return shift(op, get<uint32_t>(a), b, a.type);
      case CType::Long: return shift(op, get<int64_t>(a), b, a.type);
      default: return shift(op, get<uint64_t>(a), b, a.type);
    }
  }
  const CType t = common_type(a.type, b.type);
  const CValue x = to_ctype(a, t), y = to_ctype(b, t);
  switch (t) {
    case CType::Int: return arith(op, get<int32_t>(x), get<int32_t>(y), t);
    case CType::UInt: return arith(op, get<uint32_t>(x), get<uint32_t>(y), t);
    case CType::Long: return arith(op, get<int64_t>(x), get<int64_t>(y), t);
    case CType::ULong: return arith(op, get<uint64_t>(x), get<uint64_t>(y), t);
    case CType::Float: return arith(op, get<float>(x), get<float>(y), t);
    case CType::Double: return arith(op, get<double>(x), get<double>(y), t);
    case CType::LongDouble: return arith(op, get<long double>(x), get<long double>(y), t);
  }
  throw EvalError("internal: bad type");
}

CValue apply(UnOp op, const CValue& a) {
  switch (op) {
    case UnOp::Plus: return a;
    case UnOp::Not:
      if (!a.is_integer())
        throw EvalError("invalid operand to unary ~ (have '" + std::string(ctype_name(a.type)) + "')");
      return CValue::integer(a.type, ~a.bits);
    case UnOp::Minus:
      if (!a.is_integer()) return CValue::floating(a.type, -a.real);
      if (a.type == CType::Int && a.as_int64() == std::numeric_limits<int32_t>::min()) overflow(a.type);
      if (a.type == CType::Long && a.as_int64() == std::numeric_limits<int64_t>::min()) overflow(a.type);
      return CValue::integer(a.type, uint64_t{0} - a.bits);
  }
  throw EvalError("internal: bad unary operator");
}

namespace {

struct IntRange {
  long double min, max;
  CType promoted;
  int bits;
  bool is_signed;
};

IntRange int_range(Scalar s) {
  switch (s) {
    case Scalar::SChar: return {-128.0L, 127.0L, CType::Int, 8, true};
    case Scalar::UChar: return {0.0L, 255.0L, CType::Int, 8, false};
    case Scalar::Short: return {-32768.0L, 32767.0L, CType::Int, 16, true};
    case Scalar::UShort: return {0.0L, 65535.0L, CType::Int, 16, false};
    case Scalar::Int: return {-2147483648.0L, 2147483647.0L, CType::Int, 32, true};
    case Scalar::UInt: return {0.0L, 4294967295.0L, CType::UInt, 32, false};
    case Scalar::Long: return {-9223372036854775808.0L, 9223372036854775807.0L, CType::Long, 64, true};
    default: return {0.0L, 18446744073709551615.0L, CType::ULong, 64, false};
  }
}

}  // namespace

CValue convert(const CValue& v, Scalar to) {
  if (to == Scalar::Float || to == Scalar::Double || to == Scalar::LongDouble) {
    const CType t = to == Scalar::Float ? CType::Float : to == Scalar::Double ? CType::Double : CType::LongDouble;
    try {
      return to_ctype(v, t);
    } catch (const EvalError&) {
      throw EvalError("conversion of " + v.str() + " (" + std::string(ctype_name(v.type)) + ") to " +
                      std::string(scalar_name(to)) + " is out of range (undefined behaviour in C)");
    }
  }
  const IntRange range = int_range(to);
  uint64_t raw = v.bits;
  if (!v.is_integer()) {
    // C truncates toward zero; a value whose integral part does not fit is undefined behaviour.
    const long double t = std::trunc(v.real);
    if (!(t >= range.min && t <= range.max))
      throw EvalError("conversion of " + v.str() + " (" + std::string(ctype_name(v.type)) + ") to " +
                      std::string(scalar_name(to)) + " is out of range (undefined behaviour in C)");
    raw = range.is_signed ? static_cast<uint64_t>(static_cast<int64_t>(t)) : static_cast<uint64_t>(t);
  }
  // Integer → narrower integer: modulo 2^bits (C for unsigned targets, GCC's definition for signed).
  if (range.bits < 64) {
    const uint64_t mask = (uint64_t{1} << range.bits) - 1;
    raw &= mask;
    if (range.is_signed && (raw >> (range.bits - 1)) != 0) raw |= ~mask;
  }
  return CValue::integer(range.promoted, raw);
}

// ---- type names ----

namespace {

struct GlTypedef {
  std::string_view name;
  Scalar scalar;
  bool is_void;
};

// The GL typedefs of <GL/gl.h> and <GL/glext.h> that name arithmetic types (and GLvoid).
constexpr GlTypedef kGlTypedefs[] = {
    {"GLbitfield", Scalar::UInt, false}, {"GLboolean", Scalar::UChar, false},
    {"GLbyte", Scalar::SChar, false},    {"GLclampd", Scalar::Double, false},
    {"GLclampf", Scalar::Float, false},  {"GLdouble", Scalar::Double, false},
    {"GLenum", Scalar::UInt, false},     {"GLfloat", Scalar::Float, false},
    {"GLint", Scalar::Int, false},       {"GLint64", Scalar::Long, false},
    {"GLshort", Scalar::Short, false},   {"GLsizei", Scalar::Int, false},
    {"GLubyte", Scalar::UChar, false},   {"GLuint", Scalar::UInt, false},
    {"GLuint64", Scalar::ULong, false},  {"GLushort", Scalar::UShort, false},
    {"GLvoid", Scalar::Int, true},
};

const GlTypedef* find_typedef(std::string_view word) {
  for (const GlTypedef& t : kGlTypedefs)
    if (t.name == word) return &t;
  return nullptr;
}

}  // namespace

bool is_type_word(std::string_view w) {
  return w == "void" || w == "char" || w == "short" || w == "int" || w == "long" || w == "float" ||
         w == "double" || w == "signed" || w == "unsigned" || find_typedef(w) != nullptr;
}

void TypeSpecifier::add(std::string_view w) {
  if (!words_.empty()) words_ += ' ';
  words_ += w;
  if (w == "void") ++void_;
  else if (w == "char") ++char_;
  else if (w == "short") ++short_;
  else if (w == "int") ++int_;
  else if (w == "long") ++long_;
  else if (w == "float") ++float_;
  else if (w == "double") ++double_;
  else if (w == "signed") ++signed_;
  else if (w == "unsigned") ++unsigned_;
  else if (const GlTypedef* t = find_typedef(w)) {
    ++typedefs_;
    typedef_scalar_ = t->scalar;
    typedef_void_ = t->is_void;
  }
}

std::optional<TypeName> TypeSpecifier::resolve() const {
  const int keywords = void_ + char_ + short_ + int_ + long_ + float_ + double_ + signed_ + unsigned_;
  TypeName out;
  out.spelling = words_;
  if (typedefs_ > 0) {
    if (typedefs_ != 1 || keywords != 0) return std::nullopt;
    out.scalar = typedef_scalar_;
    out.is_void = typedef_void_;
    return out;
  }
  if (void_) {
    if (keywords != 1) return std::nullopt;
    out.is_void = true;
    return out;
  }
  if (signed_ + unsigned_ > 1 || int_ > 1 || char_ > 1 || short_ > 1 || long_ > 2 || float_ > 1 || double_ > 1)
    return std::nullopt;
  const bool sign_words = signed_ + unsigned_ > 0;
  if (float_) {
    if (keywords != 1) return std::nullopt;
    out.scalar = Scalar::Float;
  } else if (double_) {
    if (keywords - double_ - long_ != 0 || long_ > 1) return std::nullopt;
    out.scalar = long_ ? Scalar::LongDouble : Scalar::Double;
  } else if (char_) {
    if (int_ || short_ || long_) return std::nullopt;
    out.scalar = unsigned_ ? Scalar::UChar : Scalar::SChar;  // plain char is signed on x86-64
  } else if (short_) {
    if (long_) return std::nullopt;
    out.scalar = unsigned_ ? Scalar::UShort : Scalar::Short;
  } else if (long_) {
    out.scalar = unsigned_ ? Scalar::ULong : Scalar::Long;
  } else if (int_ || sign_words) {
    out.scalar = unsigned_ ? Scalar::UInt : Scalar::Int;
  } else {
    return std::nullopt;
  }
  return out;
}

// ---- expression parsing ----

namespace {

struct BinaryOperator {
  BinOp op;
  int precedence;
};

std::optional<BinaryOperator> binary_operator(Tok kind) {
  switch (kind) {
    case Tok::Pipe: return BinaryOperator{BinOp::Or, kOr};
    case Tok::Caret: return BinaryOperator{BinOp::Xor, kXor};
    case Tok::Amp: return BinaryOperator{BinOp::And, kAnd};
    case Tok::Shl: return BinaryOperator{BinOp::Shl, kShift};
    case Tok::Shr: return BinaryOperator{BinOp::Shr, kShift};
    case Tok::Plus: return BinaryOperator{BinOp::Add, kAdditive};
    case Tok::Minus: return BinaryOperator{BinOp::Sub, kAdditive};
    case Tok::Star: return BinaryOperator{BinOp::Mul, kMultiplicative};
    case Tok::Slash: return BinaryOperator{BinOp::Div, kMultiplicative};
    case Tok::Percent: return BinaryOperator{BinOp::Mod, kMultiplicative};
    default: return std::nullopt;
  }
}

bool is_qualifier(std::string_view w) { return w == "const" || w == "volatile"; }

class ExpressionParser {
 public:
  ExpressionParser(Lexer& lex, NameResolver& names) : lex_(lex), names_(names) {}

  CValue binary(int min_precedence) {
    enter(lex_.peek());
    CValue lhs = unary();
    for (;;) {
      const Token op_token = lex_.peek();
      const auto op = binary_operator(op_token.kind);
      if (!op || op->precedence < min_precedence) break;
      lex_.next();
      const CValue rhs = binary(op->precedence + 1);
      try {
        lhs = apply(op->op, lhs, rhs);
      } catch (const EvalError& e) {
        lex_.fail(op_token, e.what());
      }
    }
    lex_.leave();
    return lhs;
  }

 private:
  void enter(const Token& at) { lex_.enter(at); }

  CValue unary() {
    const Token t = lex_.peek();
    UnOp op{};
    switch (t.kind) {
      case Tok::Plus: op = UnOp::Plus; break;
      case Tok::Minus: op = UnOp::Minus; break;
      case Tok::Tilde: op = UnOp::Not; break;
      case Tok::LParen: return at_cast(lex_) ? cast() : parenthesized();
      default: return primary();
    }
    lex_.next();
    enter(t);
    const CValue operand = unary();
    lex_.leave();
    try {
      return apply(op, operand);
    } catch (const EvalError& e) {
      lex_.fail(t, e.what());
    }
  }

  CValue cast() {
    const Token open = lex_.next();
    const Token type_token = lex_.peek();
    const TypeName type = parse_type_name(lex_);
    if (lex_.peek().kind == Tok::Star) lex_.fail(lex_.peek(), "pointer casts are only allowed on array arguments");
    if (!lex_.accept(Tok::RParen)) lex_.fail(lex_.peek(), "expected ')' after the type name of a cast");
    if (type.is_void) lex_.fail(type_token, "cannot cast a value to void");
    enter(open);
    const CValue operand = unary();
    lex_.leave();
    try {
      return convert(operand, type.scalar);
    } catch (const EvalError& e) {
      lex_.fail(open, e.what());
    }
  }

  CValue parenthesized() {
    lex_.next();
    const CValue inner = binary(kOr);  // binary() counts the nesting level
    if (!lex_.accept(Tok::RParen)) lex_.fail(lex_.peek(), "expected ')', got " + describe(lex_.peek()));
    return inner;
  }

  CValue primary() {
    const Token t = lex_.peek();
    if (t.kind == Tok::Number) {
      lex_.next();
      try {
        return parse_number(t.text);
      } catch (const EvalError& e) {
        lex_.fail(t, e.what());
      }
    }
    if (t.kind == Tok::Identifier && !is_type_word(t.text) && !is_qualifier(t.text)) {
      lex_.next();
      return names_.value_of(t, lex_);
    }
    lex_.fail(t, "expected an expression, got " + describe(t));
  }

  Lexer& lex_;
  NameResolver& names_;
};

}  // namespace

CValue parse_expression(Lexer& lex, NameResolver& names, int min_precedence) {
  return ExpressionParser(lex, names).binary(min_precedence);
}

bool at_cast(Lexer& lex) {
  if (lex.peek().kind != Tok::LParen) return false;
  const Token& next = lex.peek(1);
  return next.kind == Tok::Identifier && (is_type_word(next.text) || is_qualifier(next.text));
}

TypeName parse_type_name(Lexer& lex) {
  TypeSpecifier spec;
  const Token first = lex.peek();
  while (lex.peek().kind == Tok::Identifier && (is_type_word(lex.peek().text) || is_qualifier(lex.peek().text))) {
    const Token w = lex.next();
    if (!is_qualifier(w.text)) spec.add(w.text);
  }
  if (spec.empty()) lex.fail(first, "expected a type name, got " + describe(first));
  auto type = spec.resolve();
  if (!type) lex.fail(first, "'" + spec.spelling() + "' is not a valid C type");
  return *type;
}

}  // namespace fl::scenes::detail
