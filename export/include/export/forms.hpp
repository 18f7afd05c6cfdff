#pragma once
// Formed features in the blanks: where each one's foot lies in the flat pattern, and its label.

#include <string>
#include <vector>

#include "core/form.hpp"
#include "core/trimesh.hpp"
#include "export/blanks.hpp"

namespace blankflat {

/// Finds each of `forms` in the flat pattern `uv` (#V x 2, mm) of `mesh` and adds its mark to
/// its blank. A meshed form's foot is the blank's face lines between its base and its own
/// faces, which it takes out of face_lines; a form left out of the mesh has a hole there,
/// which it takes out of holes (it is not cut). The hole is the one whose box is that of the
/// flat positions of the vertices on the foot's CAD edges, within `tolerance` (mm, the
/// contours' chordal tolerance). Returns the indices of the forms not found. Throws Error when
/// uv does not match the mesh.
std::vector<int> locate_forms(std::vector<Blank>& blanks, const TriMesh& mesh,
                              const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                              const std::vector<FormFeature>& forms, double tolerance);

/// "FORM UP H3.7": which way the feature rises (towards whoever looks at the drawing, as up
/// bends do, or away) and how high, mm.
std::string form_label(const FormFeature& form);

/// The height (mm) of a mark's label, written centred on its foot's middle: 0.15 the foot's
/// smaller extent, less where the label would be wider than the foot, between 1.5 and 5 mm,
/// readable at 1:1.
double form_label_height(const FormMark& mark);

}  // namespace blankflat
