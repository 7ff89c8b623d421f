// Constant expressions with C's semantics (C99 on x86-64 Linux: int 32-bit, long and long long
// 64-bit, FLT_EVAL_METHOD 0, so a float operation is computed in float), as GCC folds them.
// Undefined behaviour (signed overflow, division by zero, out-of-range floating→integer or
// double→float conversion, bad shifts) is an error rather than a guess.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "lexer.h"

namespace fl::scenes::detail {

// The type of a value after the integer promotions. long and long long are both 64-bit here and
// behave identically, so one pair stands for both.
enum class CType : uint8_t { Int, UInt, Long, ULong, Float, Double, LongDouble };

// Every arithmetic type a cast, a parameter or an array element can name.
enum class Scalar : uint8_t { SChar, UChar, Short, UShort, Int, UInt, Long, ULong, Float, Double, LongDouble };

std::string_view ctype_name(CType t);    // "int", "unsigned long", "double", ...
std::string_view scalar_name(Scalar s);  // "signed char", "unsigned short", "float", ...

struct CValue {
  CType type = CType::Int;
  uint64_t bits = 0;     // integers: the value, sign-extended to 64 bits for signed types
  long double real = 0;  // floating types: the value, exactly representable in `type`

  static CValue integer(CType t, uint64_t raw);  // wraps `raw` to the width of t
  static CValue floating(CType t, long double v);
  static CValue of_int(int32_t v) { return integer(CType::Int, static_cast<uint64_t>(int64_t{v})); }

  bool is_integer() const { return type <= CType::ULong; }
  bool is_signed_integer() const { return type == CType::Int || type == CType::Long; }
  int64_t as_int64() const { return static_cast<int64_t>(bits); }  // integers only
  long double value() const;                                       // exact, for any type
  std::string str() const;                                         // "3", "0.1", "1e+10"
};

// An expression that C would not accept or whose behaviour C leaves undefined. The parser turns it
// into a ParseError at the offending operator or operand.
class EvalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

CValue parse_number(std::string_view pp_number);

enum class BinOp : uint8_t { Mul, Div, Mod, Add, Sub, Shl, Shr, And, Xor, Or };
enum class UnOp : uint8_t { Plus, Minus, Not };
CValue apply(BinOp op, const CValue& a, const CValue& b);
CValue apply(UnOp op, const CValue& a);

// C's conversion to `to` (as by assignment, argument passing or a cast), then promoted.
CValue convert(const CValue& v, Scalar to);

// ---- type names ----

struct TypeName {
  bool is_void = false;  // `void` / `GLvoid`, only meaningful as `void *`
  Scalar scalar = Scalar::Int;
  std::string spelling;  // as written, for messages: "unsigned int", "GLfloat"
};

// C's type keywords, the GL typedefs the language knows (GLfloat, GLenum, ...), and GLvoid.
bool is_type_word(std::string_view word);
// Accumulates type words in any order, as C allows ("short unsigned int"); empty result if the
// combination is not a C type.
class TypeSpecifier {
 public:
  void add(std::string_view word);
  bool empty() const { return words_.empty(); }
  std::optional<TypeName> resolve() const;
  std::string spelling() const { return words_; }

 private:
  std::string words_;
  int void_ = 0, char_ = 0, short_ = 0, int_ = 0, long_ = 0, float_ = 0, double_ = 0, signed_ = 0,
      unsigned_ = 0, typedefs_ = 0;
  Scalar typedef_scalar_ = Scalar::Int;
  bool typedef_void_ = false;
};

// ---- expression parsing ----

// Resolves an identifier inside an expression; it may consume more tokens (`name[k]`).
class NameResolver {
 public:
  virtual CValue value_of(const Token& name, Lexer& lex) = 0;

 protected:
  ~NameResolver() = default;
};

// Precedence levels of the binary operators, lowest first (C's order).
enum Precedence : int { kOr = 1, kXor, kAnd, kShift, kAdditive, kMultiplicative };

// An expression whose binary operators bind at least as tightly as `min_precedence`
// (kOr: a whole argument; kMultiplicative: the `k` of `name + k`).
CValue parse_expression(Lexer& lex, NameResolver& names, int min_precedence = kOr);

// Whether the next tokens are `(` type-name `)`.
bool at_cast(Lexer& lex);
// Parses type words and qualifiers up to (not including) the closing `)` or `*`.
TypeName parse_type_name(Lexer& lex);

}  // namespace fl::scenes::detail
