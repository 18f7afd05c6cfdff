#include "export/forms.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "core/error.hpp"

namespace blankflat {

namespace {

using Eigen::Vector2d;

struct Box {
  Vector2d lo = Vector2d::Constant(1e300), hi = Vector2d::Constant(-1e300);
  void add(const Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box& b) {
    add(b.lo);
    add(b.hi);
  }
  bool empty() const { return lo.x() > hi.x(); }
};

Box box_of(const Contour& contour) {
  const auto [lo, hi] = bounding_box(contour);
  Box box;
  box.add(lo);
  box.add(hi);
  return box;
}

// The flat box of the mesh's vertices on the form's foot edges.
Box foot_box(const TriMesh& mesh, const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
             const FormFeature& form) {
  const std::set<int> foot(form.foot_edges.begin(), form.foot_edges.end());
  Box box;
  for (const EdgeTag& tag : mesh.edge_tags) {
    if (tag.curve < 0 || tag.curve >= static_cast<int>(mesh.curves.size()) ||
        !foot.count(mesh.curves[static_cast<size_t>(tag.curve)].cad_edge))
      continue;
    box.add(uv.row(tag.a).transpose());
    box.add(uv.row(tag.b).transpose());
  }
  return box;
}

}  // namespace

std::string form_label(const FormFeature& form) {
  return fmt::format("FORM {} H{:.3g}", form.up ? "UP" : "DOWN", form.height);
}

double form_label_height(const FormMark& mark) {
  // A character of sans-serif text is about 0.6 of its height wide.
  const double fits = 0.9 * mark.size.x() / (0.6 * static_cast<double>(mark.label.size()));
  return std::clamp(std::min(0.15 * mark.size.minCoeff(), fits), 1.5, 5.0);
}

std::vector<int> locate_forms(std::vector<Blank>& blanks, const TriMesh& mesh,
                              const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                              const std::vector<FormFeature>& forms, double tolerance) {
  if (uv.rows() != mesh.V.rows()) {
    throw Error(fmt::format("the flat positions have {} rows but the mesh has {} vertices",
                            uv.rows(), mesh.V.rows()));
  }
  std::vector<int> missing;
  for (size_t i = 0; i < forms.size(); ++i) {
    const FormFeature& form = forms[i];
    FormMark mark;
    mark.form = static_cast<int>(i);
    mark.label = form_label(form);
    Blank* home = nullptr;
    Box box;
    if (form.meshed) {
      const auto of_foot = [&](const FaceLine& line) {
        const bool a = line.face_a == form.base, b = line.face_b == form.base;
        const int other = a ? line.face_b : line.face_a;
        return (a || b) &&
               std::find(form.faces.begin(), form.faces.end(), other) != form.faces.end();
      };
      for (Blank& blank : blanks) {
        for (const FaceLine& line : blank.face_lines) {
          if (!of_foot(line)) continue;
          mark.outline.push_back(line.curve);
          box.add(box_of(line.curve));
          home = &blank;
        }
        if (home != &blank) continue;
        blank.face_lines.erase(
            std::remove_if(blank.face_lines.begin(), blank.face_lines.end(), of_foot),
            blank.face_lines.end());
        break;
      }
    } else {
      const Box foot = foot_box(mesh, uv, form);
      const double near = 2.0 * tolerance + 1e-3;
      for (Blank& blank : blanks) {
        for (size_t h = 0; !foot.empty() && h < blank.holes.size(); ++h) {
          const Box hole = box_of(blank.holes[h]);
          if ((hole.lo - foot.lo).cwiseAbs().maxCoeff() > near ||
              (hole.hi - foot.hi).cwiseAbs().maxCoeff() > near)
            continue;
          mark.outline.push_back(blank.holes[h]);
          box = hole;
          blank.holes.erase(blank.holes.begin() + static_cast<std::ptrdiff_t>(h));
          home = &blank;
          break;
        }
        if (home != nullptr) break;
      }
    }
    if (home == nullptr) {
      missing.push_back(static_cast<int>(i));
      continue;
    }
    mark.centre = 0.5 * (box.lo + box.hi);
    mark.size = box.hi - box.lo;
    home->forms.push_back(std::move(mark));
  }
  return missing;
}

}  // namespace blankflat
