#pragma once
// The check every export step makes of the flat pattern it is given (internal to export).

#include <fmt/format.h>

#include <string_view>

#include "core/error.hpp"
#include "core/trimesh.hpp"
#include "mesh/io.hpp"

namespace blankflat::export_detail {

/// Throws Error unless `uv` has a finite row per vertex of `mesh`; `action` ("write", "place")
/// says what there then is no blank to do.
inline void check_flat_pattern(const TriMesh& mesh, const VertexUV& uv, std::string_view action) {
  if (uv.rows() != mesh.V.rows()) {
    throw Error(
        fmt::format("the flat positions have {} rows but the mesh has {} vertices; pass the "
                    "flat pattern of this mesh",
                    uv.rows(), mesh.V.rows()));
  }
  if (!all_finite(uv)) {
    throw Error(fmt::format("the flat pattern has non-finite coordinates; the flattening failed, "
                            "so there is no blank to {}",
                            action),
                ErrorCode::folded);
  }
}

}  // namespace blankflat::export_detail
