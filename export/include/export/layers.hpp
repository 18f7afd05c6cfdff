#pragma once
// The DXF layers a drawing's entities go on, by role: blankflat's own names, Autodesk
// Inventor's flat-pattern names, or a shop's map read from a file.

#include <array>
#include <filesystem>
#include <string>

namespace blankflat {

/// What an entity of the drawing is.
enum class LayerRole {
  outline,       ///< outer contours
  holes,         ///< inner contours
  bend_up,       ///< centre lines of up bends
  bend_down,     ///< centre lines of down bends
  bend_tangent,  ///< where bends meet their flanges
  bend_notes,    ///< bend labels
  face_lines,    ///< CAD face boundaries that are not bends
  center_marks,  ///< crosses at round holes' centres
  countersinks,  ///< countersinks and counterbores: a second operation, not a cut
  forms,         ///< the feet of formed features (embosses, beads): a form tool's, not a cut
  notes,         ///< the part's name, thickness and area
};
inline constexpr int kLayerRoles = 11;

/// The role's name in a layer map file: "outline", "holes", "bend_up", ...
const char* role_name(LayerRole role);

struct Layer {
  std::string name;
  int colour = 7;  ///< AutoCAD colour index, 1..255
};

/// A layer per role.
struct LayerSet {
  std::array<Layer, kLayerRoles> layers;
  const Layer& operator[](LayerRole role) const { return layers[static_cast<size_t>(role)]; }
  Layer& operator[](LayerRole role) { return layers[static_cast<size_t>(role)]; }
};

/// blankflat's layers: OUTLINE, HOLES, BEND_UP, BEND_DOWN, BEND_TANGENT, BEND_NOTES,
/// FACE_LINES, CENTER_MARKS, COUNTERSINK, FORMS, NOTES.
LayerSet blankflat_layers();

/// Inventor's flat-pattern layers where it has one: IV_OUTER_PROFILE, IV_INTERIOR_PROFILES,
/// IV_BEND, IV_BEND_DOWN, IV_TANGENT, IV_FEATURE_PROFILES, IV_ARC_CENTERS; blankflat's names
/// for the notes, countersinks and forms.
LayerSet inventor_layers();

/// "blankflat", "inventor", or the path of a JSON file mapping role names to a layer name or
/// to {"name": ..., "color": ACI}; roles it leaves out keep blankflat's layer. Throws Error
/// when the file cannot be read, is not such a map, names an unknown role, or gives a name
/// DXF cannot take (empty, over 255 characters, or one of <>/\":;?*|=`) or a colour outside
/// 1..255.
LayerSet layer_set(const std::string& preset_or_file);

}  // namespace blankflat
