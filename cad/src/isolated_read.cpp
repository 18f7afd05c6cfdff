#include "cad/isolated_read.hpp"

#include <csignal>
#include <cstring>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "core/child_process.hpp"
#include "core/error.hpp"
#include "file_check.hpp"

namespace blankflat {

namespace fs = std::filesystem;

namespace {

// The child sends 'E', the ErrorCode as one byte and the message for an Error, or 'S' and the
// result.
constexpr char kErrorReply = 'E';
constexpr char kResultReply = 'S';

// Flat binary form of CadParts, field by field (keep it in step with load_parts.hpp,
// load_sheet.hpp and trimesh.hpp; a test compares every field after the trip): the mesh of a large
// panel is megabytes, and the same machine reads what it wrote, so neither text nor byte order
// matters.
class Writer {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put(const std::string& text) {
    put(text.size());
    bytes_ += text;
  }
  template <class Matrix>
  void put_matrix(const Matrix& m) {
    put(static_cast<long>(m.rows()));
    put(static_cast<long>(m.cols()));
    bytes_.append(reinterpret_cast<const char*>(m.data()),
                  sizeof(typename Matrix::Scalar) * m.size());
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, take(sizeof value), sizeof value);
    return value;
  }
  std::string get_string() {
    const auto size = get<size_t>();
    return std::string(take(size), size);
  }
  template <class Matrix>
  void get_matrix(Matrix& m) {
    const auto rows = get<long>();
    const auto cols = get<long>();
    if (rows < 0 || cols < 0) throw std::length_error("negative size");
    m.resize(rows, cols);
    std::memcpy(m.data(), take(sizeof(typename Matrix::Scalar) * m.size()),
                sizeof(typename Matrix::Scalar) * m.size());
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  const char* take(size_t size) {
    if (size > bytes_.size() - at_) throw std::length_error("truncated");
    const char* data = bytes_.data() + at_;
    at_ += size;
    return data;
  }
  std::string_view bytes_;
  size_t at_ = 0;
};

void put_strings(Writer& out, const std::vector<std::string>& texts) {
  out.put(texts.size());
  for (const std::string& text : texts) out.put(text);
}

std::vector<std::string> get_strings(Reader& in) {
  std::vector<std::string> texts(in.get<size_t>());
  for (std::string& text : texts) text = in.get_string();
  return texts;
}

void put_ints(Writer& out, const std::vector<int>& values) {
  out.put(values.size());
  for (const int value : values) out.put(value);
}

std::vector<int> get_ints(Reader& in) {
  std::vector<int> values(in.get<size_t>());
  for (int& value : values) value = in.get<int>();
  return values;
}

void put_sheet(Writer& out, const CadSheet& sheet) {
  const TriMesh& mesh = sheet.mesh;
  out.put_matrix(mesh.V);
  out.put_matrix(mesh.F);
  out.put_matrix(mesh.face_tags);
  out.put(mesh.curves.size());
  for (const CadCurve& curve : mesh.curves) {
    out.put(curve.cad_edge);
    out.put(curve.kind);
    out.put_matrix(curve.centre);
    out.put_matrix(curve.axis);
    out.put(curve.radius);
  }
  out.put(mesh.edge_tags.size());
  for (const EdgeTag& tag : mesh.edge_tags) out.put(tag);
  out.put(mesh.charts.size());
  for (const FaceChart& chart : mesh.charts) {
    out.put(chart.face);
    out.put(chart.kind);
    out.put_matrix(chart.origin);
    out.put_matrix(chart.direction);
    out.put(chart.radius);
    out.put(chart.sin_half_angle);
    out.put(chart.cos_half_angle);
    out.put(chart.slant_offset);
    out.put(chart.factor);
    out.put(chart.stiffness);
  }
  out.put(sheet.thickness);
  out.put(sheet.bends.size());
  for (const SheetBend& bend : sheet.bends) {
    out.put(bend.face);
    out.put(bend.shape);
    out.put(bend.inner_radius);
    out.put(bend.angle_deg);
    out.put(bend.k_factor);
  }
  out.put(sheet.countersinks.size());
  for (const Countersink& c : sheet.countersinks) {
    out.put(c.face);
    out.put_matrix(c.centre);
    out.put_matrix(c.axis);
    out.put(c.cut_diameter);
    out.put(c.diameter);
    out.put(c.angle_deg);
    out.put(c.side);
  }
  out.put(sheet.forms.size());
  for (const FormFeature& form : sheet.forms) {
    out.put(form.base);
    out.put(form.faces.size());
    for (const int face : form.faces) out.put(face);
    out.put(form.foot_edges.size());
    for (const int edge : form.foot_edges) out.put(edge);
    out.put_matrix(form.centre);
    out.put(form.height);
    out.put(static_cast<char>(form.up));
    out.put(static_cast<char>(form.meshed));
  }
  out.put(sheet.sewn_edges.size());
  for (const std::array<int, 2>& pair : sheet.sewn_edges) out.put(pair);
  out.put(sheet.cad_faces);
  out.put(sheet.faces_used);
  out.put(sheet.solids);
  out.put(sheet.chordal_deflection);
  out.put(sheet.max_edge_length);
  out.put(sheet.read_seconds);
  out.put(sheet.tessellate_seconds);
  out.put(sheet.folded_points);
  put_strings(out, sheet.warnings);
}

CadSheet get_sheet(Reader& in) {
  CadSheet sheet;
  TriMesh& mesh = sheet.mesh;
  in.get_matrix(mesh.V);
  in.get_matrix(mesh.F);
  in.get_matrix(mesh.face_tags);
  mesh.curves.resize(in.get<size_t>());
  for (CadCurve& curve : mesh.curves) {
    curve.cad_edge = in.get<int>();
    curve.kind = in.get<CurveKind>();
    in.get_matrix(curve.centre);
    in.get_matrix(curve.axis);
    curve.radius = in.get<double>();
  }
  mesh.edge_tags.resize(in.get<size_t>());
  for (EdgeTag& tag : mesh.edge_tags) tag = in.get<EdgeTag>();
  mesh.charts.resize(in.get<size_t>());
  for (FaceChart& chart : mesh.charts) {
    chart.face = in.get<int>();
    chart.kind = in.get<FaceChart::Kind>();
    in.get_matrix(chart.origin);
    in.get_matrix(chart.direction);
    chart.radius = in.get<double>();
    chart.sin_half_angle = in.get<double>();
    chart.cos_half_angle = in.get<double>();
    chart.slant_offset = in.get<double>();
    chart.factor = in.get<double>();
    chart.stiffness = in.get<double>();
  }
  sheet.thickness = in.get<double>();
  sheet.bends.resize(in.get<size_t>());
  for (SheetBend& bend : sheet.bends) {
    bend.face = in.get<int>();
    bend.shape = in.get_string();
    bend.inner_radius = in.get<double>();
    bend.angle_deg = in.get<double>();
    bend.k_factor = in.get<double>();
  }
  sheet.countersinks.resize(in.get<size_t>());
  for (Countersink& c : sheet.countersinks) {
    c.face = in.get<int>();
    in.get_matrix(c.centre);
    in.get_matrix(c.axis);
    c.cut_diameter = in.get<double>();
    c.diameter = in.get<double>();
    c.angle_deg = in.get<double>();
    c.side = in.get_string();
  }
  sheet.forms.resize(in.get<size_t>());
  for (FormFeature& form : sheet.forms) {
    form.base = in.get<int>();
    form.faces.resize(in.get<size_t>());
    for (int& face : form.faces) face = in.get<int>();
    form.foot_edges.resize(in.get<size_t>());
    for (int& edge : form.foot_edges) edge = in.get<int>();
    in.get_matrix(form.centre);
    form.height = in.get<double>();
    form.up = in.get<char>() != 0;
    form.meshed = in.get<char>() != 0;
  }
  sheet.sewn_edges.resize(in.get<size_t>());
  for (std::array<int, 2>& pair : sheet.sewn_edges) pair = in.get<std::array<int, 2>>();
  sheet.cad_faces = in.get<int>();
  sheet.faces_used = in.get<int>();
  sheet.solids = in.get<int>();
  sheet.chordal_deflection = in.get<double>();
  sheet.max_edge_length = in.get<double>();
  sheet.read_seconds = in.get<double>();
  sheet.tessellate_seconds = in.get<double>();
  sheet.folded_points = in.get<int>();
  sheet.warnings = get_strings(in);
  return sheet;
}

std::string encode(const CadParts& parts) {
  Writer out;
  out.put(static_cast<char>(parts.assembly));
  out.put(parts.parts.size());
  for (const CadPart& part : parts.parts) {
    put_strings(out, {part.name, part.product, part.material, part.colour, part.error});
    out.put(part.quantity);
    put_ints(out, part.bodies);
    out.put(static_cast<char>(part.mirrored));
    out.put(part.error_code);
    put_sheet(out, part.sheet);
  }
  out.put(parts.skipped.size());
  for (const SkippedBody& body : parts.skipped) {
    put_strings(out, {body.name, body.product, body.reason});
    put_ints(out, body.bodies);
  }
  put_strings(out, parts.warnings);
  out.put(parts.read_seconds);
  return out.take();
}

CadParts decode(std::string_view bytes) {
  Reader in(bytes);
  CadParts parts;
  parts.assembly = in.get<char>() != 0;
  parts.parts.resize(in.get<size_t>());
  for (CadPart& part : parts.parts) {
    std::vector<std::string> texts = get_strings(in);
    if (texts.size() != 5) throw std::length_error("part texts");
    part.name = texts[0];
    part.product = texts[1];
    part.material = texts[2];
    part.colour = texts[3];
    part.error = texts[4];
    part.quantity = in.get<int>();
    part.bodies = get_ints(in);
    part.mirrored = in.get<char>() != 0;
    part.error_code = in.get<ErrorCode>();
    part.sheet = get_sheet(in);
  }
  parts.skipped.resize(in.get<size_t>());
  for (SkippedBody& body : parts.skipped) {
    std::vector<std::string> texts = get_strings(in);
    if (texts.size() != 3) throw std::length_error("skipped texts");
    body.name = texts[0];
    body.product = texts[1];
    body.reason = texts[2];
    body.bodies = get_ints(in);
  }
  parts.warnings = get_strings(in);
  parts.read_seconds = in.get<double>();
  if (!in.done()) throw std::length_error("trailing bytes");
  return parts;
}

std::string seconds_text(double seconds) {
  std::ostringstream out;
  out << seconds;
  return out.str();
}

// Runs `read` (which returns the encoded result) in a child and returns the encoded result, or
// throws the Error the child threw or the one that says how the child ended.
template <class Read>
std::string read_in_child(const fs::path& path, bool verbose, const IsolationOptions& isolation,
                          Read&& read) {
  // The format names the file in the messages below; its damage checks are the child's, which
  // refuses a damaged file with the same error (checking here too read the file twice).
  const std::string format = detect_cad_format(path) == CadFormat::step ? "STEP" : "IGES";
  const ChildOutcome outcome = run_in_child(
      [&]() -> std::string {
        try {
          return kResultReply + read();
        } catch (const Error& e) {
          // Under a tight memory limit a refusal may be an allocation that failed unseen.
          if (e.of_the_input() && came_near_memory_limit()) throw std::bad_alloc();
          return kErrorReply + std::string(1, static_cast<char>(e.code())) + e.what();
        }
      },
      {isolation.timeout_seconds, isolation.max_memory_mb, verbose});
  const std::string name = path.string();
  switch (outcome.end) {
    case ChildOutcome::End::finished:
      if (outcome.output.size() >= 2 && outcome.output[0] == kErrorReply) {
        const auto code = static_cast<unsigned char>(outcome.output[1]);
        throw Error(outcome.output.substr(2), code <= static_cast<unsigned char>(ErrorCode::crashed)
                                                  ? static_cast<ErrorCode>(code)
                                                  : ErrorCode::other);
      }
      if (!outcome.output.empty() && outcome.output[0] == kResultReply)
        return outcome.output.substr(1);
      break;
    case ChildOutcome::End::crashed:
      if (outcome.signal == SIGINT || outcome.signal == SIGTERM) {
        throw Error(name + ": interrupted while reading this " + format + " file",
                    ErrorCode::interrupted);
      }
      if (outcome.signal == SIGKILL) {
        throw Error(name + ": the process reading this " + format + " file was killed (" +
                        signal_text(outcome.signal) +
                        "), most often because the machine ran out of memory; "
                        "coarsen the tessellation with --deflection or --max-edge",
                    ErrorCode::out_of_memory);
      }
      throw Error(name + ": OpenCASCADE crashed with " + signal_text(outcome.signal) +
                      " while reading this " + format +
                      " file; the file is probably damaged: repair it or export it again",
                  ErrorCode::crashed);
    case ChildOutcome::End::timed_out:
      throw Error(
          name + ": reading this " + format + " file took longer than " +
              seconds_text(isolation.timeout_seconds) +
              " s and was stopped; a small file that takes so long is damaged, a large one needs "
              "--read-timeout raised or a coarser --deflection",
          ErrorCode::timeout);
    case ChildOutcome::End::failed:
      if (outcome.out_of_memory) {
        throw Error(name + ": reading this " + format +
                        " file ran out of memory; coarsen the "
                        "tessellation with --deflection or --max-edge, or give it more memory",
                    ErrorCode::out_of_memory);
      }
      throw Error(name + ": the process reading this " + format +
                      " file stopped without a result (exit code " +
                      std::to_string(outcome.exit_code) +
                      "); the file is probably damaged: repair it or export it again",
                  ErrorCode::crashed);
  }
  throw Error(name + ": the process reading this " + format +
                  " file sent back no result it could read; "
                  "the file is probably damaged: repair it or export it again",
              ErrorCode::crashed);
}

}  // namespace

CadParts load_parts_isolated(const fs::path& path, const CadOptions& options,
                             const IsolationOptions& isolation) {
  const std::string bytes = read_in_child(path, options.verbose, isolation,
                                          [&] { return encode(load_parts(path, options)); });
  try {
    return decode(bytes);
  } catch (const std::length_error&) {
    throw Error(path.string() +
                    ": the process reading this file sent back a damaged mesh; please report it "
                    "with the input file",
                ErrorCode::crashed);
  }
}

CadInfo describe_isolated(const fs::path& path, bool verbose, const IsolationOptions& isolation) {
  const std::string text = read_in_child(
      path, verbose, isolation, [&] { return nlohmann::json(describe(path, verbose)).dump(); });
  try {
    return nlohmann::json::parse(text).get<CadInfo>();
  } catch (const nlohmann::json::exception&) {
    throw Error(path.string() +
                    ": the process reading this file sent back a damaged description; please "
                    "report it with the input file",
                ErrorCode::crashed);
  }
}

}  // namespace blankflat
