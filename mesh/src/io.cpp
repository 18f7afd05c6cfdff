#include "mesh/io.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io_format.hpp"
#include "mesh/file_kinds.hpp"

namespace blankflat {

namespace fs = std::filesystem;
using namespace mesh_io;

// Binary STL and PLY are little-endian; values are copied as they lie in memory.
static_assert(std::endian::native == std::endian::little, "mesh I/O assumes a little-endian host");

namespace {

void check_readable(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) {
    throw Error("cannot read " + quoted(path) + ": the file does not exist", ErrorCode::unreadable);
  }
  if (fs::is_directory(status)) {
    throw Error("cannot read " + quoted(path) + ": it is a folder, not a mesh file",
                ErrorCode::unreadable);
  }
}

// Reads at most `limit` bytes (all when limit is 0) and the file's full size.
std::string read_bytes(const fs::path& path, std::uintmax_t limit, std::uintmax_t* size) {
  check_readable(path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in)
    throw Error("cannot open " + quoted(path) + ": check its permissions", ErrorCode::unreadable);
  const auto end = in.tellg();
  if (end < 0)
    throw Error("cannot read " + quoted(path) + ": it is not a regular file",
                ErrorCode::unreadable);
  *size = static_cast<std::uintmax_t>(end);
  if (*size == 0)
    throw Error("cannot read " + quoted(path) + ": the file is empty", ErrorCode::unreadable);
  const std::uintmax_t n = limit == 0 ? *size : std::min(limit, *size);
  std::string data(static_cast<size_t>(n), '\0');
  in.seekg(0);
  in.read(data.data(), static_cast<std::streamsize>(n));
  if (!in)
    throw Error("reading " + quoted(path) + " failed: " + "an input/output error",
                ErrorCode::unreadable);
  return data;
}

bool starts_with_word(std::string_view text, std::string_view word) {
  const size_t i = text.find_first_not_of(" \t\r\n");
  return i != std::string_view::npos && text.substr(i, word.size()) == word;
}

// The format of a file from its extension and the first bytes of its content.
MeshFormat format_of(const fs::path& path, std::string_view head, std::uintmax_t size) {
  const std::string ext = lower_extension(path);
  const bool has_nul = head.substr(0, 4096).find('\0') != std::string_view::npos;
  if (ext == ".stl") {
    if (size >= 84 && 84 + 50 * std::uintmax_t{binary_stl_count(head)} == size) {
      return MeshFormat::stl_binary;
    }
    // A binary header may also start with "solid"; NUL bytes give it away.
    if (starts_with_word(head, "solid") && !has_nul) return MeshFormat::stl_ascii;
    // Binary STL data nearly always holds NUL bytes (zero coordinates, padding); text that
    // does not start with "solid" is another format under the wrong name (shorter than a
    // binary header, it is reported as a cut binary STL).
    if (!has_nul && size >= 84) {
      fail(path,
           "not an STL file: it does not start with 'solid' (ASCII STL) and its size does not "
           "match a binary STL's triangle count; check the file's format and extension");
    }
    return MeshFormat::stl_binary;
  }
  if (ext == ".ply") {
    if (head.substr(0, 4) != "ply\n" && head.substr(0, 5) != "ply\r\n") {
      fail(path, "not a PLY file: the first line is not 'ply'");
    }
    const size_t at = head.find("\nformat ");
    if (at == std::string_view::npos) fail(path, "the PLY header has no 'format' line");
    const std::string_view kind = head.substr(at + 8, 21);
    if (kind.starts_with("ascii")) return MeshFormat::ply_ascii;
    if (kind.starts_with("binary_little_endian")) return MeshFormat::ply_binary;
    if (kind.starts_with("binary_big_endian")) {
      fail(path, "big-endian binary PLY is not supported; save it as ASCII or little-endian");
    }
    fail(path, "the PLY header names an unknown format (expected ascii or binary_little_endian)");
  }
  if (ext == ".obj" || ext == ".off") {
    if (has_nul) fail(path, "the file holds binary data, not " + ext.substr(1) + " text");
    return ext == ".obj" ? MeshFormat::obj : MeshFormat::off;
  }
  throw Error(
      quoted(path) + ": unknown mesh format '" + ext + "'; use " + extension_list(kMeshExtensions),
      ErrorCode::unreadable);
}

}  // namespace

MeshFormat detect_mesh_format(const fs::path& path) {
  std::uintmax_t size = 0;
  const std::string head = read_bytes(path, 4096, &size);
  return format_of(path, head, size);
}

TriMesh read_mesh(const fs::path& path) {
  std::uintmax_t size = 0;
  return read_mesh_bytes(read_bytes(path, 0, &size), path);
}

TriMesh read_mesh_bytes(std::string_view data, const fs::path& path) {
  if (data.empty())
    throw Error("cannot read " + quoted(path) + ": the file is empty", ErrorCode::unreadable);
  switch (format_of(path, data, data.size())) {
    case MeshFormat::obj:
      return read_obj(path, data);
    case MeshFormat::off:
      return read_off(path, data);
    case MeshFormat::stl_ascii:
      return read_stl_ascii(path, data);
    case MeshFormat::stl_binary:
      return read_stl_binary(path, data);
    case MeshFormat::ply_ascii:
      return read_ply(path, data, false);
    case MeshFormat::ply_binary:
      return read_ply(path, data, true);
    case MeshFormat::automatic:
      break;
  }
  throw std::logic_error("format_of returned no format");
}

namespace {

void write_any(const fs::path& path, const TriMesh& mesh, const VertexUV* uv,
               const WriteMeshOptions& options) {
  if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.vertex_count())) {
    throw std::out_of_range("write_mesh: a triangle refers to a vertex outside V");
  }
  MeshFormat format = options.format;
  if (format == MeshFormat::automatic) {
    const std::string ext = lower_extension(path);
    if (ext == ".obj") {
      format = MeshFormat::obj;
    } else if (ext == ".off") {
      format = MeshFormat::off;
    } else if (ext == ".stl") {
      format = options.binary ? MeshFormat::stl_binary : MeshFormat::stl_ascii;
    } else if (ext == ".ply") {
      format = options.binary ? MeshFormat::ply_binary : MeshFormat::ply_ascii;
    } else {
      throw Error(quoted(path) + ": cannot write mesh format '" + ext + "'; use " +
                      extension_list(kMeshExtensions),
                  ErrorCode::bad_option);
    }
  }
  if (uv != nullptr && !(format == MeshFormat::obj || format == MeshFormat::ply_ascii ||
                         format == MeshFormat::ply_binary)) {
    throw Error(
        quoted(path) + ": OFF and STL files have no place for flat positions; use .obj or .ply",
        ErrorCode::bad_option);
  }
  if (uv != nullptr && uv->rows() != mesh.V.rows()) {
    throw Error("the flat positions have " + std::to_string(uv->rows()) +
                " rows but the mesh has " + std::to_string(mesh.V.rows()) + " vertices");
  }
  const bool binary = format == MeshFormat::stl_binary || format == MeshFormat::ply_binary;
  write_file_atomically(
      path,
      [&](std::ostream& stream) {
        Out o(stream);
        switch (format) {
          case MeshFormat::obj:
            write_obj(o, mesh, uv);
            break;
          case MeshFormat::off:
            write_off(o, mesh);
            break;
          case MeshFormat::stl_ascii:
            write_stl_ascii(o, mesh);
            break;
          case MeshFormat::stl_binary:
            write_stl_binary(o, mesh);
            break;
          case MeshFormat::ply_ascii:
            write_ply(o, mesh, false, uv, options.vertex_thickness);
            break;
          case MeshFormat::ply_binary:
            write_ply(o, mesh, true, uv, options.vertex_thickness);
            break;
          case MeshFormat::automatic:
            break;
        }
        o.finish();
      },
      binary);
}

}  // namespace

void write_mesh(const fs::path& path, const TriMesh& mesh, const WriteMeshOptions& options) {
  write_any(path, mesh, nullptr, options);
}

void write_mesh(const fs::path& path, const TriMesh& mesh, const VertexUV& uv,
                const WriteMeshOptions& options) {
  write_any(path, mesh, &uv, options);
}

}  // namespace blankflat
