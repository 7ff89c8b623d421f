// The scene language: C statements in, a Scene out, or an error that names file:line:column.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fixedlight/scenes/scene.h"

namespace fl::scenes {

// Thrown for anything that is not a valid scene: a lexical or syntax error, an unknown call or
// name, a wrong argument count or type, an array too short for what the call reads. what() is
// "file:line:column: error: message" so that editors can jump to it.
class ParseError : public std::runtime_error {
 public:
  ParseError(SourceLocation where, std::string message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// The one wording for a GL, GLU or GLUT call fixedlight neither models nor accepts, used by the
// parser, the recorder and the trace importer alike: "glBitmap is not supported by fixedlight".
std::string unsupported_call_message(std::string_view name);

// Parses scene text; `path` names it in errors and in Scene::path.
Scene parse_scene(std::string_view text, const std::string& path);

// Reads and parses a file; an unreadable file is a ParseError at line 0.
Scene load_scene(const std::filesystem::path& file);

}  // namespace fl::scenes
