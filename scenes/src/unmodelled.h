// What fixedlight accepts without modelling: calls (glHint, glTexCoord2f, glBlendFunc, ...) and
// capabilities (GL_TEXTURE_2D, GL_FOG, ...) that real programs use. The reference replays them,
// the engine ignores them, and each is classified here by what it can change:
//  - nothing that is compared (hints, texture coordinates without a texture, evaluator switches):
//    the scene gets one note per kind;
//  - the pixels of the frames that draw while it is in effect (a texture, fog, blending, ...):
//    those frames are marked "not comparable: uses GL_TEXTURE_2D", and the others are compared;
//  - vertices too (user clip planes): the frames' vertices are not compared either.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "call_table.h"
#include "fixedlight/scenes/scene.h"

namespace fl::scenes::detail {

enum class Effect : uint8_t {
  None,               // cannot change a compared output
  Pixels,             // changes the pixels of what is drawn while in effect
  VerticesAndPixels,  // changes which vertices there are, too
};

struct Unmodelled {
  std::string_view kind;  // one note per kind: "texture coordinates", "fog", ...
  Effect effect = Effect::None;
  std::string_view why;   // completes the note: "... ignored: <why>"
};

// For a call the table flags kUnmodelled.
const Unmodelled& unmodelled_call(Fn fn);
// For a capability (glEnable/glDisable) or client array the parser classifies as Accepted.
const Unmodelled& unmodelled_capability(uint32_t cap);
const Unmodelled& unmodelled_client_state(uint32_t array);

// The scene's notes: one per kind, with the names used and a count.
class NoteCollector {
 public:
  void add(std::string_view kind, std::string_view why, std::string_view name, const SourceLocation& where);
  std::vector<SceneNote> take() { return std::move(notes_); }

 private:
  std::vector<SceneNote> notes_;
};

// Follows the state the unmodelled calls set (capabilities enabled outside glBegin/glEnd, the
// colour mask) through the scene and records, per frame, what was in effect when it drew.
class ComparabilityTracker {
 public:
  void call(const FnInfo& info, const Call& c);
  void end_frame();
  std::vector<FrameComparability> take() { return std::move(frames_); }

 private:
  void use(std::string_view what, Effect effect);

  struct Enabled {
    uint32_t cap;
    std::string_view name;
    Effect effect;
  };
  bool in_begin_ = false;
  bool color_mask_off_ = false;  // some channel of glColorMask is GL_FALSE
  std::vector<Enabled> enabled_;
  FrameComparability current_;
  std::vector<FrameComparability> frames_;
};

}  // namespace fl::scenes::detail
