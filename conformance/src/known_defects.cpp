// The known reference defects, parsed once from the compiled-in JSON.
#include "fixedlight/conformance/known_defects.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>

#include "fixedlight/lighting/derive.h"
#include "fixedlight/lighting/spec_conditions.h"

namespace fl::conformance {

extern const char kKnownDefectsJson[];

const std::vector<KnownDefect>& known_defects() {
  static const std::vector<KnownDefect> defects = [] {
    std::vector<KnownDefect> out;
    for (const auto& j : nlohmann::json::parse(kKnownDefectsJson)) {
      KnownDefect d;
      d.id = j.at("id").get<std::string>();
      d.title = j.at("title").get<std::string>();
      d.scenes = j.at("scenes").get<std::vector<std::string>>();
      d.drivers = j.at("drivers").get<std::vector<std::string>>();
      d.spec = j.at("spec").get<std::string>();
      d.mesa = j.at("mesa").get<std::string>();
      d.mesa_versions = j.at("mesa_versions").get<std::vector<std::string>>();
      // "variation": one name for every driver, or {"llvmpipe": name, "softpipe": name}.
      if (j.contains("variation") && !j.at("variation").is_null()) {
        const auto& v = j.at("variation");
        for (const std::string& driver : d.drivers) {
          const std::string name = v.is_string() ? v.get<std::string>() : v.at(driver).get<std::string>();
          const uint32_t bit = lighting::variation_from_name(name);
          if (bit == 0) throw std::runtime_error("known_defects.json: unknown variation " + name);
          d.variations[driver] = {bit, name};
        }
      }
      if (j.contains("unreproducible")) d.unreproducible = j.at("unreproducible").get<std::string>();
      if (j.contains("signature")) {
        const std::string name = j.at("signature").get<std::string>();
        d.signature = lighting::spec_condition_from_name(name);
        if (d.signature == 0) throw std::runtime_error("known_defects.json: unknown signature " + name);
      }
      out.push_back(std::move(d));
    }
    return out;
  }();
  return defects;
}

const KnownDefect::Variation* KnownDefect::variation_for(const std::string& driver) const {
  const auto it = variations.find(driver);
  return it == variations.end() ? nullptr : &it->second;
}

const KnownDefect* known_defect_for(const std::string& scene, const std::string& driver) {
  for (const KnownDefect& d : known_defects()) {
    const bool scene_listed = std::find(d.scenes.begin(), d.scenes.end(), scene) != d.scenes.end();
    const bool driver_listed = std::find(d.drivers.begin(), d.drivers.end(), driver) != d.drivers.end();
    if (scene_listed && driver_listed) return &d;
  }
  return nullptr;
}

}  // namespace fl::conformance
