#include "gl_names.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace fl::scenes::detail {

const HeaderMacro* find_header_macro(std::string_view name) {
  const auto macros = header_macros();
  const auto it = std::lower_bound(macros.begin(), macros.end(), name,
                                   [](const HeaderMacro& m, std::string_view n) { return m.name < n; });
  return it != macros.end() && it->name == name ? &*it : nullptr;
}

bool is_header_function(std::string_view name) {
  const auto fns = header_functions();
  return std::binary_search(fns.begin(), fns.end(), name);
}

namespace {
char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

// Vendor-suffixed names (GL_FOO_EXT) are the worse suggestion when a core name is as close.
bool has_vendor_suffix(std::string_view name) {
  const auto underscore = name.rfind('_');
  if (underscore == std::string_view::npos || underscore + 1 >= name.size()) return false;
  const auto suffix = name.substr(underscore + 1);
  return suffix.size() >= 2 && std::all_of(suffix.begin(), suffix.end(),
                                           [](char c) { return std::isupper(static_cast<unsigned char>(c)); }) &&
         (suffix == "EXT" || suffix == "ARB" || suffix == "NV" || suffix == "ATI" || suffix == "SGIS" ||
          suffix == "SGIX" || suffix == "IBM" || suffix == "MESA" || suffix == "APPLE" || suffix == "KHR" ||
          suffix == "OES" || suffix == "AMD" || suffix == "INTEL" || suffix == "SUN" || suffix == "HP" ||
          suffix == "SGI" || suffix == "WIN" || suffix == "PGI" || suffix == "OML" || suffix == "NVX" ||
          suffix == "3DFX" || suffix == "INGR" || suffix == "REND" || suffix == "S3" || suffix == "OVR");
}
}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Case differences cost nothing here; they are a tie-breaker (see better_suggestion).
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
  for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        cur[j] = std::min(cur[j], prev2[j - 2] + 1);
    }
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return prev[m];
}

std::size_t suggestion_limit(std::string_view wrong) {
  return wrong.size() <= 4 ? 1 : wrong.size() <= 12 ? 2 : 3;
}

bool better_suggestion(std::string_view wrong, std::string_view candidate, std::string_view best) {
  const auto case_misses = [&](std::string_view s) {
    std::size_t misses = s.size() == wrong.size() ? 0 : 1;
    for (std::size_t i = 0; i < std::min(s.size(), wrong.size()); ++i) misses += s[i] != wrong[i];
    return misses;
  };
  const bool cp = candidate.starts_with(wrong), bp = best.starts_with(wrong);
  if (cp != bp) return cp;  // the user stopped typing early
  const bool cv = has_vendor_suffix(candidate), bv = has_vendor_suffix(best);
  if (cv != bv) return !cv;
  const auto cm = case_misses(candidate), bm = case_misses(best);
  if (cm != bm) return cm < bm;
  return candidate < best;
}

std::string closest_macro(std::string_view wrong) {
  return closest_name(wrong, [](auto&& visit) {
    for (const HeaderMacro& m : header_macros())
      if (!m.value.empty()) visit(m.name);
  });
}

}  // namespace fl::scenes::detail
