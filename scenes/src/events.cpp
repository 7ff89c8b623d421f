#include "fixedlight/scenes/events.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fl::scenes {

namespace {

struct Word {
  std::string_view text;
  std::size_t column = 0;  // 1-based
};

std::vector<Word> words(std::string_view line) {
  std::vector<Word> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size() || line[i] == '#') break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    out.push_back({line.substr(start, i - start), start + 1});
  }
  return out;
}

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return u;
}

std::optional<int> number(std::string_view s) {
  int v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<int> key_code(std::string_view s) {
  if (s.size() == 1) return static_cast<unsigned char>(s[0]);
  const std::string u = upper(s);
  if (u == "ESC" || u == "ESCAPE") return 27;
  if (u == "ENTER" || u == "RETURN") return 13;
  if (u == "TAB") return 9;
  if (u == "SPACE") return 32;
  if (u == "BACKSPACE") return 8;
  if (u == "DELETE") return 127;
  if (auto v = number(s); v && *v >= 0 && *v <= 255) return v;
  return std::nullopt;
}

std::optional<int> special_code(std::string_view s) {
  const std::string u = upper(s);
  if (u.size() >= 2 && u[0] == 'F')
    if (auto n = number(std::string_view(u).substr(1)); n && *n >= 1 && *n <= 12) return *n;  // GLUT_KEY_F1 = 1
  static const std::pair<const char*, int> kKeys[] = {
      {"LEFT", 100}, {"UP", 101}, {"RIGHT", 102}, {"DOWN", 103}, {"PAGE_UP", 104}, {"PAGE_DOWN", 105},
      {"HOME", 106}, {"END", 107}, {"INSERT", 108}};
  for (auto [name, code] : kKeys)
    if (u == name) return code;
  return std::nullopt;
}

}  // namespace

EventScript parse_events(std::string_view text, const std::string& path) {
  EventScript script;
  std::size_t line_no = 0, at = 0;
  while (at <= text.size()) {
    const std::size_t nl = std::min(text.find('\n', at), text.size());
    const std::string_view line = text.substr(at, nl - at);
    at = nl + 1;
    ++line_no;
    std::vector<Word> w = words(line);
    if (w.empty()) {
      if (nl == text.size()) break;
      continue;
    }
    const auto fail = [&](const Word& where, const std::string& message) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ":" + std::to_string(where.column) +
                               ": error: " + message);
    };
    Event e;
    std::size_t k = 0;
    for (; k < w.size(); ++k) {
      const std::string u = upper(w[k].text);
      if (u == "SHIFT") e.modifiers |= 1;
      else if (u == "CTRL") e.modifiers |= 2;
      else if (u == "ALT") e.modifiers |= 4;
      else break;
    }
    if (k == w.size()) fail(w.back(), "expected an event after the modifiers");
    const Word& verb = w[k];
    const std::string v = upper(verb.text);
    const auto arg = [&](std::size_t i) -> const Word& {
      if (k + i >= w.size()) fail(w.back(), "'" + std::string(verb.text) + "' needs more arguments");
      return w[k + i];
    };
    const auto int_arg = [&](std::size_t i, const char* what) {
      const Word& a = arg(i);
      const auto n = number(a.text);
      if (!n) fail(a, std::string("expected ") + what + ", got '" + std::string(a.text) + "'");
      return *n;
    };
    std::size_t used = 1;
    const auto position = [&](std::size_t i) {  // optional "at X Y"
      if (k + i < w.size() && upper(w[k + i].text) == "AT") {
        e.x = int_arg(i + 1, "an x coordinate");
        e.y = int_arg(i + 2, "a y coordinate");
        used = i + 3;
      }
    };
    if (v == "FRAMES") {
      const int n = int_arg(1, "a frame count");
      if (n < 1) fail(arg(1), "the frame count must be at least 1");
      script.frames = n;
      used = 2;
      if (k + used < w.size()) fail(w[k + used], "unexpected '" + std::string(w[k + used].text) + "'");
      continue;
    } else if (v == "KEY" || v == "KEYUP") {
      e.kind = v == "KEY" ? Event::Kind::Key : Event::Kind::KeyUp;
      const auto c = key_code(arg(1).text);
      if (!c) fail(arg(1), "unknown key '" + std::string(arg(1).text) + "'");
      e.code = *c;
      used = 2;
      position(2);
    } else if (v == "SPECIAL" || v == "SPECIALUP") {
      e.kind = v == "SPECIAL" ? Event::Kind::Special : Event::Kind::SpecialUp;
      const auto c = special_code(arg(1).text);
      if (!c) fail(arg(1), "unknown special key '" + std::string(arg(1).text) + "' (F1..F12, LEFT, UP, RIGHT, DOWN, PAGE_UP, PAGE_DOWN, HOME, END, INSERT)");
      e.code = *c;
      used = 2;
      position(2);
    } else if (v == "MOUSE" || v == "CLICK") {
      const std::string b = upper(arg(1).text);
      e.kind = Event::Kind::Mouse;
      e.code = b == "LEFT" ? 0 : b == "MIDDLE" ? 1 : b == "RIGHT" ? 2 : -1;
      if (e.code < 0) fail(arg(1), "expected left, middle or right, got '" + std::string(arg(1).text) + "'");
      std::size_t i = 2;
      if (v == "MOUSE") {
        const std::string s = upper(arg(2).text);
        if (s != "DOWN" && s != "UP") fail(arg(2), "expected down or up, got '" + std::string(arg(2).text) + "'");
        e.state = s == "UP" ? 1 : 0;
        i = 3;
      }
      e.x = int_arg(i, "an x coordinate");
      e.y = int_arg(i + 1, "a y coordinate");
      used = i + 2;
      if (v == "CLICK") {
        Event press = e;
        press.redisplay = false;
        script.events.push_back(press);
        e.state = 1;
      }
    } else if (v == "MOTION" || v == "PASSIVE") {
      e.kind = v == "MOTION" ? Event::Kind::Motion : Event::Kind::Passive;
      e.x = int_arg(1, "an x coordinate");
      e.y = int_arg(2, "a y coordinate");
      used = 3;
    } else if (v == "MENU") {
      e.kind = Event::Kind::Menu;
      e.code = int_arg(1, "a menu value");
      used = 2;
    } else if (v == "WAIT") {
      e.kind = Event::Kind::Wait;
      e.code = int_arg(1, "milliseconds");
      if (e.code < 0) fail(arg(1), "the wait must not be negative");
      e.redisplay = false;  // the program runs through the wait on its own: its frames, no extra one
      used = 2;
    } else {
      fail(verb, "unknown event '" + std::string(verb.text) +
                     "' (key, keyup, special, specialup, mouse, click, motion, passive, menu, wait, frames)");
    }
    if (k + used < w.size()) fail(w[k + used], "unexpected '" + std::string(w[k + used].text) + "'");
    script.events.push_back(e);
    if (nl == text.size()) break;
  }
  return script;
}

EventScript load_events(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": error: cannot read the events file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.size() > (std::size_t{16} << 20)) throw std::runtime_error(file.string() + ": error: the events file is larger than 16 MiB");
  return parse_events(text, file.string());
}

}  // namespace fl::scenes
