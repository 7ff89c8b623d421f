// Known reference defects: the places where OSMesa departs from the GL specification, each with
// the scenes that show it. They live in one data file, conformance/known_defects.json, compiled
// into the library.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace fl::conformance {

struct KnownDefect {
  std::string id;                     // stable name, e.g. "two-sided-back-material-x-only"
  std::string title;
  std::vector<std::string> scenes;    // scene file names that show it
  std::vector<std::string> drivers;   // "llvmpipe", "softpipe"
  std::string spec;                   // what the GL specification says
  std::string mesa;                   // what Mesa does, and where
  std::vector<std::string> mesa_versions;  // versions measured
  // The engine's lighting::Variation that reproduces the defect under each driver (none: no
  // variation can): a scene's difference counts as this defect only if the engine with the
  // variation on matches the reference.
  struct Variation {
    uint32_t bit = 0;
    std::string name;
  };
  std::map<std::string, Variation> variations;  // by driver name
  std::string unreproducible;                   // why no variation exists, when none does
  // A condition of the vertices that identifies the defect on any scene where no variation can
  // (lighting::SpecCondition bit, 0 for none): used when only the spec mode differs.
  uint32_t signature = 0;
  const Variation* variation_for(const std::string& driver) const;
};

const std::vector<KnownDefect>& known_defects();
// The defect a scene (by file name) is listed for under this driver, or nullptr.
const KnownDefect* known_defect_for(const std::string& scene_file_name, const std::string& driver);

}  // namespace fl::conformance
