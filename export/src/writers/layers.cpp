#include "export/layers.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace blankflat {

namespace {

constexpr const char* kRoleNames[kLayerRoles] = {
    "outline",    "holes",        "bend_up",      "bend_down", "bend_tangent", "bend_notes",
    "face_lines", "center_marks", "countersinks", "forms",     "notes"};

LayerSet make(const std::array<const char*, kLayerRoles>& names) {
  // Colours by role: cut geometry white/red, up bends green, down bends blue, countersinks
  // orange, forms magenta, the rest grey.
  constexpr std::array<int, kLayerRoles> colours = {7, 1, 3, 5, 8, 3, 9, 6, 30, 200, 8};
  LayerSet set;
  for (int i = 0; i < kLayerRoles; ++i) set.layers[i] = {names[i], colours[i]};
  return set;
}

void check_name(const std::string& name, const std::string& where) {
  if (name.empty() || name.size() > 255 ||
      name.find_first_of("<>/\\\":;?*|=`") != std::string::npos) {
    throw Error(where + ": the layer name '" + name +
                    "' cannot be a DXF layer (empty, over 255 characters, or one "
                    "of <>/\\\":;?*|=`); choose another",
                ErrorCode::bad_option);
  }
}

}  // namespace

const char* role_name(LayerRole role) { return kRoleNames[static_cast<size_t>(role)]; }

LayerSet blankflat_layers() {
  return make({"OUTLINE", "HOLES", "BEND_UP", "BEND_DOWN", "BEND_TANGENT", "BEND_NOTES",
               "FACE_LINES", "CENTER_MARKS", "COUNTERSINK", "FORMS", "NOTES"});
}

LayerSet inventor_layers() {
  return make({"IV_OUTER_PROFILE", "IV_INTERIOR_PROFILES", "IV_BEND", "IV_BEND_DOWN", "IV_TANGENT",
               "BEND_NOTES", "IV_FEATURE_PROFILES", "IV_ARC_CENTERS", "COUNTERSINK", "FORMS",
               "NOTES"});
}

LayerSet layer_set(const std::string& preset_or_file) {
  if (preset_or_file == "blankflat") return blankflat_layers();
  if (preset_or_file == "inventor") return inventor_layers();
  const std::string where = "layer map '" + preset_or_file + "'";
  std::ifstream in(preset_or_file);
  if (!in) {
    throw Error(where +
                    " cannot be read: give 'blankflat', 'inventor' or a JSON file mapping roles to "
                    "layer names",
                ErrorCode::bad_option);
  }
  nlohmann::json map;
  try {
    map = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + " is not valid JSON (" + e.what() + ")", ErrorCode::bad_option);
  }
  if (!map.is_object())
    throw Error(where + " must be a JSON object mapping role names to layer names",
                ErrorCode::bad_option);
  LayerSet set = blankflat_layers();
  for (const auto& [key, value] : map.items()) {
    int role = -1;
    for (int i = 0; i < kLayerRoles; ++i) {
      if (key == kRoleNames[i]) role = i;
    }
    if (role < 0) {
      std::string known;
      for (const char* name : kRoleNames) known += std::string(known.empty() ? "" : ", ") + name;
      throw Error(where + ": unknown role '" + key + "'; the roles are " + known,
                  ErrorCode::bad_option);
    }
    Layer& layer = set.layers[role];
    if (value.is_string()) {
      layer.name = value.get<std::string>();
    } else if (value.is_object() && value.contains("name") && value["name"].is_string()) {
      layer.name = value["name"].get<std::string>();
      if (value.contains("color")) {
        const nlohmann::json& colour = value["color"];
        if (!colour.is_number_integer() || colour.get<int>() < 1 || colour.get<int>() > 255) {
          throw Error(
              where + ": the color of '" + key + "' must be an AutoCAD colour index from 1 to 255",
              ErrorCode::bad_option);
        }
        layer.colour = colour.get<int>();
      }
    } else {
      throw Error(where + ": '" + key +
                      "' must map to a layer name or to {\"name\": ..., \"color\": 1..255}",
                  ErrorCode::bad_option);
    }
    check_name(layer.name, where);
  }
  return set;
}

}  // namespace blankflat
