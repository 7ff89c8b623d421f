// A program's GL command stream turned into a scene file: the one place both ways in of real
// programs end, the recording layer under a running program (fixedlight record) and the apitrace
// importer (fixedlight import), so that the same program gives the same scene either way.
//
// It is fed the calls the program made, in order, with the values it passed. It keeps the state
// a scene file cannot hold as such and writes what GL saw instead:
//  * client arrays are copied when a draw reads them (glVertexPointer only says where they are),
//    into declared arrays of the array's own type, one element per index from 0 to the largest
//    index the draw reads (elements it does not read are 0), and pointed at with stride 0; the
//    gl*Pointer and glEnable/DisableClientState calls the scene needs are written before the
//    draw. Identical arrays are declared once;
//  * display lists are kept when compiled (glNewList ... glEndList, with client arrays copied at
//    compile time as GL does) and written out where glCallList/glCallLists execute them;
//  * values read through pointers (glLightfv, glLoadMatrixd, ...) become declared arrays of
//    exactly the values GL reads; floats are written so that they read back bit-identical.
// Frames end as the scene language says (glutSwapBuffers; glFlush/glFinish only in a
// single-buffered window; a flush right before another frame end is the same frame), and a
// range of frames can be kept: earlier frames keep their state calls and lose their drawing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixedlight/scenes/scene.h"

namespace fl::scenes {

// What a pointer argument points to.
struct Memory {
  static constexpr std::size_t kUnbounded = std::numeric_limits<std::size_t>::max();
  const void* data = nullptr;
  std::size_t bytes = kUnbounded;    // readable from data; kUnbounded: as many as GL reads (a live program)
  std::shared_ptr<const void> keep;  // keeps `data` alive until the stream is done with it (trace blobs)
};

// One argument as the program passed it, in the parameter type of the call table.
struct ProgramArg {
  int64_t integer = 0;  // enums, bitfields, booleans, integers
  double real = 0.0;    // GLfloat arguments hold the float's value exactly
  Memory memory;        // pointer parameters
  static ProgramArg i(int64_t v) {
    ProgramArg a;
    a.integer = v;
    return a;
  }
  static ProgramArg r(double v) {
    ProgramArg a;
    a.real = v;
    return a;
  }
  static ProgramArg p(const void* data, std::size_t bytes = Memory::kUnbounded, std::shared_ptr<const void> keep = {}) {
    ProgramArg a;
    a.memory = {data, bytes, std::move(keep)};
    return a;
  }
};

// The stream cannot become a scene: what and why (a value a scene cannot hold, a pointer whose
// memory is shorter than what GL reads, the output past its size limit).
class StreamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StreamOptions {
  std::string header;             // the header comment (lines without comment markers)
  int first_frame = 0;            // frames kept: [first_frame, last_frame]
  int last_frame = -1;            // -1: every frame
  std::size_t max_bytes = std::size_t{256} << 20;  // the scene parser's file limit
};

class ProgramStream {
 public:
  explicit ProgramStream(StreamOptions options);
  ~ProgramStream();
  ProgramStream(const ProgramStream&) = delete;
  ProgramStream& operator=(const ProgramStream&) = delete;

  // The window, once, before the first call (glutInitWindowSize/glutInitDisplayMode).
  void window(int width, int height, uint32_t display_mode);
  // A call of the scene language (the call table's Fn), arguments in its parameter types.
  void call(Fn fn, std::span<const ProgramArg> args);
  void call(Fn fn, std::initializer_list<ProgramArg> args) { call(fn, std::span<const ProgramArg>(args.begin(), args.size())); }

  // Display lists.
  void new_list(uint32_t list, uint32_t mode);  // GL_COMPILE or GL_COMPILE_AND_EXECUTE
  void end_list();
  void call_list(uint32_t list);
  void call_lists(int64_t n, uint32_t type, const Memory& lists);
  void list_base(uint32_t base);
  void delete_lists(uint32_t list, int64_t range);
  bool compiling_list() const;

  // The header comment, when it is known only at the end (replaces StreamOptions::header).
  void set_header(std::string header);
  // A comment line written at this point of the scene.
  void comment(const std::string& text);

  // Frames completed so far, counted in the recorded stream (not only the kept ones).
  int frames_ended() const;
  // The last kept frame has ended: nothing more needs to be fed.
  bool done() const;
  // The scene file's text. Call once, at the end.
  std::string finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fl::scenes
