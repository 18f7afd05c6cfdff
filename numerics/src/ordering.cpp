#include "numerics/ordering.hpp"

#include <Eigen/OrderingMethods>
#include <algorithm>

namespace blankflat::numerics {

std::vector<int> elimination_order(const UpperGraph& g) {
  const int n = g.vertex_count();
  // AMD reads the pattern only, but through a matrix with values.
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> lower = lower_pattern<double>(g);
  std::fill(lower.valuePtr(), lower.valuePtr() + lower.nonZeros(), 1.0);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::AMDOrdering<int>()(lower.selfadjointView<Eigen::Lower>(), order);
  return {order.indices().data(), order.indices().data() + n};
}

}  // namespace blankflat::numerics
