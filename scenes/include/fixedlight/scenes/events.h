// The events file of `fixedlight record --events FILE`: input for a GLUT program's callbacks,
// one event per line, each followed by a redisplay. `#` starts a comment.
//
//   key a            keyboard callback: a character, a decimal code (27), ESC, ENTER, TAB,
//                    SPACE, BACKSPACE or DELETE; optional "at X Y" (default: the window centre)
//   keyup a          keyboard-up callback, the same keys
//   special UP       special-key callback: F1..F12, LEFT, UP, RIGHT, DOWN, PAGE_UP, PAGE_DOWN,
//                    HOME, END, INSERT; optional "at X Y"
//   specialup UP
//   mouse left down X Y   mouse callback: left, middle or right; down or up; window coordinates
//   click left X Y        a press then a release (two callbacks, one redisplay)
//   motion X Y       motion callback (a button held)
//   passive X Y      passive-motion callback
//   menu VALUE       the current menu's callback with VALUE
//   wait MS          MS ms of virtual time with no input: timers fire when due, the idle function
//                    runs, and the frames they ask for are drawn (no redisplay of its own)
//   shift/ctrl/alt   prefixes an event with glutGetModifiers' bits: "shift key a"
//   frames N         how many frames to record when --frames is not given
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fl::scenes {

struct Event {
  enum class Kind { Key, KeyUp, Special, SpecialUp, Mouse, Motion, Passive, Menu, Wait };
  Kind kind = Kind::Key;
  int code = 0;       // key, special key, mouse button, menu value, or milliseconds
  int state = 0;      // mouse: GLUT_DOWN (0) or GLUT_UP (1)
  int x = -1, y = -1; // -1: the window centre (filled in by the recorder)
  int modifiers = 0;  // GLUT_ACTIVE_SHIFT 1, GLUT_ACTIVE_CTRL 2, GLUT_ACTIVE_ALT 4
  bool redisplay = true;  // false for the press of a click: its release brings the redisplay
};

struct EventScript {
  std::vector<Event> events;
  std::optional<int> frames;  // a `frames N` line
};

// Parses an events file; throws std::runtime_error "file:line:column: error: message".
EventScript parse_events(std::string_view text, const std::string& path);
EventScript load_events(const std::filesystem::path& file);

}  // namespace fl::scenes
