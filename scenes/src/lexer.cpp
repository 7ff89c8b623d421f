#include "lexer.h"

#include <cstdio>

#include "fixedlight/scenes/parser.h"

namespace fl::scenes::detail {

namespace {
bool is_ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_ident_char(char c) { return is_ident_start(c) || is_digit(c); }
}  // namespace

std::string describe(const Token& t) {
  switch (t.kind) {
    case Tok::End: return "end of file";
    case Tok::Identifier: return "'" + std::string(t.text) + "'";
    case Tok::Number: return "number '" + std::string(t.text) + "'";
    case Tok::String: return "string literal " + std::string(t.text);
    case Tok::Char: return "character constant " + std::string(t.text);
    case Tok::Invalid: return "invalid token";
    default: return "'" + std::string(t.text) + "'";
  }
}

Lexer::Lexer(std::string_view text, std::shared_ptr<const std::string> file)
    : text_(text), file_(std::move(file)) {
  // A UTF-8 byte order mark, as some editors write and C compilers skip.
  if (text_.starts_with("\xEF\xBB\xBF")) pos_ = line_start_ = 3;
}

void Lexer::fail(const Token& at, const std::string& message) const {
  throw ParseError(where(at), message);
}

const Token& Lexer::peek(std::size_t ahead) {
  while (ahead_.size() <= ahead) ahead_.push_back(scan());
  if (ahead == 0 && ahead_.front().kind == Tok::Invalid) fail(ahead_.front(), std::string(ahead_.front().text));
  return ahead_[ahead];
}

Token Lexer::next() {
  peek(0);
  Token t = ahead_.front();
  ahead_.pop_front();
  previous_line_ = t.line;
  previous_end_column_ = t.column + static_cast<uint32_t>(t.text.size());
  if (messages_.size() > 4 && ahead_.empty()) messages_.clear();
  return t;
}

bool Lexer::accept(Tok kind) {
  if (peek().kind != kind) return false;
  next();
  return true;
}

Token Lexer::make(Tok kind, std::size_t begin, std::size_t end, uint32_t column) const {
  return Token{kind, text_.substr(begin, end - begin), line_, column};
}

Token Lexer::invalid(std::string message, uint32_t line, uint32_t column) {
  messages_.push_back(std::move(message));
  return Token{Tok::Invalid, messages_.back(), line, column};
}

std::optional<Token> Lexer::skip_space_and_comments() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++pos_;
      ++line_;
      line_start_ = pos_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') {
      const uint32_t line = line_;
      const auto column = static_cast<uint32_t>(pos_ - line_start_ + 1);
      pos_ += 2;
      bool closed = false;
      while (pos_ < text_.size()) {
        if (text_[pos_] == '*' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/') {
          pos_ += 2;
          closed = true;
          break;
        }
        if (text_[pos_] == '\n') {
          ++line_;
          line_start_ = pos_ + 1;
        }
        ++pos_;
      }
      // Reported at the comment's start, which is where the mistake is.
      if (!closed) return invalid("unterminated /* comment", line, column);
    } else {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

Token Lexer::scan() {
  if (auto error = skip_space_and_comments()) return *error;
  const auto column = static_cast<uint32_t>(pos_ - line_start_ + 1);
  if (pos_ >= text_.size()) return Token{Tok::End, {}, line_, column};
  const std::size_t begin = pos_;
  const char c = text_[pos_];

  // A name or number longer than kMaxWordChars is refused whole: no pasted program has one, and
  // every message that quotes a word, and every search for a near name, stays small.
  const auto too_long = [&](const char* what) {
    return invalid(std::string(what) + " of " + std::to_string(pos_ - begin) + " characters (at most " +
                       std::to_string(kMaxWordChars) + ")",
                   line_, column);
  };
  if (is_ident_start(c)) {
    while (pos_ < text_.size() && is_ident_char(text_[pos_])) ++pos_;
    if (pos_ - begin > kMaxWordChars) return too_long("a name");
    return make(Tok::Identifier, begin, pos_, column);
  }
  if (is_digit(c) || (c == '.' && pos_ + 1 < text_.size() && is_digit(text_[pos_ + 1]))) {
    // C's pp-number: digits, letters, '_', '.', and a sign right after e/E/p/P.
    ++pos_;
    while (pos_ < text_.size()) {
      const char d = text_[pos_];
      if ((d == '+' || d == '-') && (text_[pos_ - 1] == 'e' || text_[pos_ - 1] == 'E' ||
                                     text_[pos_ - 1] == 'p' || text_[pos_ - 1] == 'P')) {
        ++pos_;
      } else if (is_ident_char(d) || d == '.') {
        ++pos_;
      } else {
        break;
      }
    }
    if (pos_ - begin > kMaxWordChars) return too_long("a number");
    return make(Tok::Number, begin, pos_, column);
  }

  const auto one = [&](Tok kind) {
    ++pos_;
    return make(kind, begin, pos_, column);
  };
  if (c == '"' || c == '\'') {
    // A string or character literal, escapes skipped over (their meaning is never needed).
    ++pos_;
    while (pos_ < text_.size() && text_[pos_] != c && text_[pos_] != '\n') {
      if (text_[pos_] == '\\' && pos_ + 1 < text_.size() && text_[pos_ + 1] != '\n') ++pos_;
      ++pos_;
    }
    if (pos_ >= text_.size() || text_[pos_] != c)
      return invalid(c == '"' ? "unterminated string literal" : "unterminated character constant", line_, column);
    ++pos_;
    return make(c == '"' ? Tok::String : Tok::Char, begin, pos_, column);
  }
  // The rest of C's punctuators, longest first.
  for (std::string_view p : {"<<=", ">>=", "...", "->", "++", "--", "&&", "||", "<=", ">=", "==", "!=", "+=", "-=",
                             "*=", "/=", "%=", "&=", "|=", "^="}) {
    if (text_.substr(pos_).starts_with(p)) {
      pos_ += p.size();
      return make(Tok::Other, begin, pos_, column);
    }
  }
  switch (c) {
    case '(': return one(Tok::LParen);
    case ')': return one(Tok::RParen);
    case '{': return one(Tok::LBrace);
    case '}': return one(Tok::RBrace);
    case '[': return one(Tok::LBracket);
    case ']': return one(Tok::RBracket);
    case ';': return one(Tok::Semicolon);
    case ',': return one(Tok::Comma);
    case '=': return one(Tok::Assign);
    case '+': return one(Tok::Plus);
    case '-': return one(Tok::Minus);
    case '*': return one(Tok::Star);
    case '/': return one(Tok::Slash);
    case '%': return one(Tok::Percent);
    case '|': return one(Tok::Pipe);
    case '&': return one(Tok::Amp);
    case '^': return one(Tok::Caret);
    case '~': return one(Tok::Tilde);
    case '<':
      if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '<') {
        pos_ += 2;
        return make(Tok::Shl, begin, pos_, column);
      }
      return one(Tok::Other);
    case '>':
      if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '>') {
        pos_ += 2;
        return make(Tok::Shr, begin, pos_, column);
      }
      return one(Tok::Other);
    case '!': case '.': case '?': case ':': return one(Tok::Other);
    case '#': {
      ++pos_;
      return invalid("preprocessor directives are not supported in scene files", line_, column);
    }
    default: break;
  }
  ++pos_;
  char shown[64];
  if (static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f)
    std::snprintf(shown, sizeof shown, "unexpected character '%c'", c);
  else
    std::snprintf(shown, sizeof shown, "unexpected byte 0x%02X", static_cast<unsigned>(static_cast<unsigned char>(c)));
  return invalid(shown, line_, column);
}

}  // namespace fl::scenes::detail
