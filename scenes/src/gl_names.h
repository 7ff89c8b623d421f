// Every macro and function name that <GL/gl.h> and <GL/glut.h> bring into a C file (gl.h, glext.h,
// glu.h, freeglut_std.h), generated at build time by scenes/cmake/gen_gl_names.cmake, plus lookups
// and "did you mean" suggestions over them.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace fl::scenes::detail {

struct HeaderMacro {
  std::string_view name;
  std::string_view value;  // replacement text when it is one numeric literal ("0x4000", "-2"), else empty
};

// Sorted by name (byte order) and unique; defined in the generated gl_names_table.cpp.
std::span<const HeaderMacro> header_macros();
// gl*/glu*/glut* functions with a prototype in those headers, sorted and unique.
std::span<const std::string_view> header_functions();

const HeaderMacro* find_header_macro(std::string_view name);
bool is_header_function(std::string_view name);

// Optimal-string-alignment distance (edits and adjacent transpositions), for suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `wrong` if it is close enough to be a plausible typo, else empty.
// Candidates are visited through `each(visit)`, which calls visit(name) for every name.
template <class Each>
std::string closest_name(std::string_view wrong, Each&& each);

// Suggestion among GL_/GLU_/GLUT_ macro names with a numeric value.
std::string closest_macro(std::string_view wrong);

constexpr std::size_t kMaxSuggestedName = 96;

// ---- implementation of the template ----
std::size_t suggestion_limit(std::string_view wrong);
// Among equally distant candidates: one that starts with `wrong`, then core names before
// vendor-suffixed ones, then the one that matches `wrong` case-exactly in more places, then byte order.
bool better_suggestion(std::string_view wrong, std::string_view candidate, std::string_view best);

template <class Each>
std::string closest_name(std::string_view wrong, Each&& each) {
  std::string best;
  std::size_t best_distance = 0;
  // No GL, GLU or GLUT name is longer than kMaxSuggestedName: a longer word gets no suggestion,
  // and a candidate whose length differs by more than the limit is not measured (the distance
  // is at least the difference), so a misspelt name costs time in its length only up to there.
  if (wrong.size() > kMaxSuggestedName) return best;
  const std::size_t limit = suggestion_limit(wrong);
  each([&](std::string_view candidate) {
    if (candidate == wrong) return;
    const std::size_t gap = candidate.size() > wrong.size() ? candidate.size() - wrong.size() : wrong.size() - candidate.size();
    if (gap > limit) return;
    const std::size_t d = edit_distance(wrong, candidate);
    if (d > limit) return;
    if (best.empty() || d < best_distance ||
        (d == best_distance && better_suggestion(wrong, candidate, best))) {
      best = std::string(candidate);
      best_distance = d;
    }
  });
  return best;
}

}  // namespace fl::scenes::detail
