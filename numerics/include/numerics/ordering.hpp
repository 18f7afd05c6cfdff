#pragma once
// Fill-reducing orderings for the sparse solves of spd_solver.hpp.

#include <vector>

#include "numerics/sparse_pattern.hpp"

namespace blankflat::numerics {

/// A fill-reducing elimination order of the graph (approximate minimum degree): order[k] is the
/// vertex eliminated k-th. Renumbering the unknowns by it once lets every system on that graph
/// be factorized in its natural order. Throws nothing but std::bad_alloc.
std::vector<int> elimination_order(const UpperGraph& g);

}  // namespace blankflat::numerics
