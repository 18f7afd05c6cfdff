#pragma once
// The one-step inverse forming solve (FlattenMethod::onestep): the equilibrium of the part's
// constant-strain membrane triangles in total plasticity, over the blank's flat positions.

#include "element_mesh.hpp"
#include "flatten/flatten.hpp"
#include "release.hpp"

namespace blankflat::flatten_detail {

/// Solves for the blank X (from the standard method's blank) whose forming into the part
/// `s` is in equilibrium, with the material, thickness and restraint of `o`; fills
/// `result`'s history and its per-triangle thickness and strains (in `s`'s triangle order).
/// Ends early, unconverged, when a Newton step cannot be solved or no step lowers the residual.
Release onestep_release(const ElementMesh& s, const Elements& el, const FlattenOptions& o,
                        const ReleaseSettings& set, Layout& X, FlatResult& result);

}  // namespace blankflat::flatten_detail
