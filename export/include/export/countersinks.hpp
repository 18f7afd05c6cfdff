#pragma once
// Countersinks and counterbores in the blanks: where each hole's second operation lies in the
// flat pattern, and its label.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/countersink.hpp"
#include "core/trimesh.hpp"
#include "export/blanks.hpp"

namespace blankflat {

/// Finds each of `countersinks` in the flat pattern `uv` (#V x 2, mm) of `mesh` and adds its
/// mark to the blank whose hole it is: the centre of the circle fitted to the flat positions
/// of the mesh's boundary vertices on its cut circle (those of its face within 0.001 mm of
/// the cut radius about its axis, in its face's plane). Returns the indices of the
/// countersinks not found (their hole has too few vertices there, or lies in no blank's hole).
/// Throws Error when uv does not match the mesh.
std::vector<int> locate_countersinks(std::vector<Blank>& blanks, const TriMesh& mesh,
                                     const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                                     const std::vector<Countersink>& countersinks);

/// "CSK Ø6.6 90° OUTER" (a countersink: its diameter where it opens, its included angle and
/// the side it opens on) or "CBORE Ø6.6 INNER" (a counterbore).
std::string countersink_label(const Countersink& countersink);

/// The height (mm) of a mark's label, written from just beyond its circle's upper right: 0.35
/// its diameter, between 1.5 and 5 mm, readable at 1:1.
double countersink_label_height(const CountersinkMark& mark);

}  // namespace blankflat
