// Tokens of the scene language: C's identifiers, pp-numbers and the few punctuators it needs.
// The lexer streams (a 256 MiB file must not become a vector of tokens) with a small lookahead.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "fixedlight/scenes/scene.h"

namespace fl::scenes::detail {

enum class Tok : uint8_t {
  End, Invalid, Identifier, Number,
  LParen, RParen, LBrace, RBrace, LBracket, RBracket, Semicolon, Comma, Assign,
  Plus, Minus, Star, Slash, Percent, Pipe, Amp, Caret, Tilde, Shl, Shr,
  // C tokens the scene language has no use for, lexed so that pasted C code gets a message about
  // the construct (and so that ignored window-system calls can be skipped) rather than about a
  // character: "..." and '.', comparisons, logical operators, compound assignments, ++ and --,
  // member access, the conditional operator.
  String, Char, Other,
};

struct Token {
  Tok kind = Tok::End;
  std::string_view text;  // the spelling in the source (for Invalid: the error message)
  uint32_t line = 0;
  uint32_t column = 0;
};

// "';'", "'('", "identifier 'foo'", "end of file": how an error message names a token.
std::string describe(const Token& t);

class Lexer {
 public:
  static constexpr std::size_t kMaxWordChars = 1024;  // the longest name or number a scene may have

  Lexer(std::string_view text, std::shared_ptr<const std::string> file);

  // The token `ahead` positions on. peek(0) throws the lexical error of an Invalid token; tokens
  // further ahead are returned as Invalid so that a lookahead never reports an error too early.
  const Token& peek(std::size_t ahead = 0);
  Token next();
  bool accept(Tok kind);  // consumes the next token if it is `kind`

  SourceLocation where(const Token& t) const { return {file_, t.line, t.column}; }
  // Just after the last token next() returned: where "expected ';'" points, as C compilers do.
  SourceLocation after_previous() const { return {file_, previous_line_, previous_end_column_}; }
  const std::shared_ptr<const std::string>& file() const { return file_; }
  [[noreturn]] void fail(const Token& at, const std::string& message) const;

  // One nesting budget for everything parsed from this text: an expression's parentheses,
  // operators and casts, and the subscripts and offsets inside it, which start parsers of their
  // own, all count against it, so that no input can recurse deep enough to overflow the stack.
  static constexpr int kMaxNesting = 256;  // deeper nesting is surely not pasted code
  void enter(const Token& at) {
    if (++nesting_ > kMaxNesting) fail(at, "expression nested too deeply (more than 256 levels)");
  }
  void leave() { --nesting_; }

 private:
  Token scan();
  Token make(Tok kind, std::size_t begin, std::size_t end, uint32_t column) const;
  Token invalid(std::string message, uint32_t line, uint32_t column);
  std::optional<Token> skip_space_and_comments();  // an Invalid token for an unterminated comment

  std::string_view text_;
  std::shared_ptr<const std::string> file_;
  std::size_t pos_ = 0;
  uint32_t line_ = 1;
  std::size_t line_start_ = 0;
  std::deque<Token> ahead_;
  uint32_t previous_line_ = 1, previous_end_column_ = 1;
  std::deque<std::string> messages_;  // owns the text of Invalid tokens (deque: stable addresses)
  int nesting_ = 0;
};

}  // namespace fl::scenes::detail
