// Writes the sample parts of this folder with OpenCASCADE, and expected.json with each one's
// analytic development (dimensions, surface area, flat length), so tests and the README can
// check blankflat against numbers that do not come from blankflat.
//
//   generate_samples <output folder>

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Builder.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <GC_MakeSegment.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_PointsToBSplineSurface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_ConicalSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_Plane.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <gp_Ax2.hxx>
#include <gp_Ax3.hxx>
#include <gp_Circ.hxx>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double area_of(const TopoDS_Shape& shape) {
  GProp_GProps props;
  BRepGProp::SurfaceProperties(shape, props);
  return props.Mass();
}

void write_step(const TopoDS_Shape& shape, const fs::path& path, const char* unit = "MM") {
  // The writer takes the unit when it is created: set it first.
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  Interface_Static::SetCVal("write.step.unit", unit);
  STEPControl_Writer writer;
  if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone || writer.Write(path.string().c_str()) != IFSelect_RetDone) {
    throw std::runtime_error("cannot write " + path.string());
  }
}

void write_iges(const TopoDS_Shape& shape, const fs::path& path) {
  IGESControl_Controller::Init();
  IGESControl_Writer writer("MM", 1);  // B-rep mode: faces keep their trimming loops
  writer.AddShape(shape);
  writer.ComputeModel();
  if (!writer.Write(path.string().c_str())) throw std::runtime_error("cannot write " + path.string());
}

TopoDS_Face face_of(const Handle(Geom_Surface)& surface, double u0, double u1, double v0, double v1) {
  BRepBuilderAPI_MakeFace make(surface, u0, u1, v0, v1, 1e-7);
  if (!make.IsDone()) throw std::runtime_error("cannot make a face");
  return make.Face();
}

TopoDS_Shape cut_holes_z(TopoDS_Shape shape, const std::vector<std::array<double, 3>>& holes, double z0, double height) {
  for (const auto& [x, y, r] : holes) {
    const TopoDS_Shape tool = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, z0), gp::DZ()), r, height).Shape();
    BRepAlgoAPI_Cut cut(shape, tool);
    if (!cut.IsDone()) throw std::runtime_error("cannot cut a hole");
    shape = cut.Shape();
  }
  return shape;
}

// The cross-section of a Z-bent strip in the XZ plane: flanges l1, l2, l3 joined by a bend
// turning left and one turning right, both of inner radius r and 90 degrees, thickness t.
TopoDS_Face z_section(double l1, double l2, double l3, double r, double t) {
  const double rm = r + 0.5 * t;  // radius of the middle of the sheet
  // Middle path: (0,0) -> (l1,0), arc about (l1, rm) to (l1+rm, rm), up to (l1+rm, rm+l2),
  // arc about (l1+2rm, rm+l2) to (l1+2rm, 2rm+l2), then l3 along +x.
  const auto pnt = [](double x, double z) { return gp_Pnt(x, 0.0, z); };
  BRepBuilderAPI_MakeWire wire;
  const auto line = [&](gp_Pnt a, gp_Pnt b) { wire.Add(BRepBuilderAPI_MakeEdge(GC_MakeSegment(a, b).Value()).Edge()); };
  const auto arc = [&](gp_Pnt a, gp_Pnt m, gp_Pnt b) { wire.Add(BRepBuilderAPI_MakeEdge(GC_MakeArcOfCircle(a, m, b).Value()).Edge()); };
  const double h = 0.5 * t, s = std::sqrt(0.5);
  const double cx1 = l1, cz1 = rm, cx2 = l1 + 2 * rm, cz2 = rm + l2;
  // The side on the left of the path (towards +z at the start): inner at bend 1, outer at 2.
  const double a1 = rm - h, a2 = rm + h;
  line(pnt(0, h), pnt(l1, h));
  arc(pnt(l1, h), pnt(cx1 + a1 * s, cz1 - a1 * s), pnt(cx1 + a1, cz1));
  line(pnt(cx1 + a1, cz1), pnt(cx1 + a1, cz2));
  arc(pnt(cx1 + a1, cz2), pnt(cx2 - a2 * s, cz2 + a2 * s), pnt(cx2, cz2 + a2));
  line(pnt(cx2, cz2 + a2), pnt(cx2 + l3, cz2 + a2));
  line(pnt(cx2 + l3, cz2 + a2), pnt(cx2 + l3, cz2 + a1));  // end cap
  // The right side, backwards: outer at bend 2... i.e. inner (radius rm - h) at bend 2.
  line(pnt(cx2 + l3, cz2 + a1), pnt(cx2, cz2 + a1));
  arc(pnt(cx2, cz2 + a1), pnt(cx2 - a1 * s, cz2 + a1 * s), pnt(cx1 + a2, cz2));
  line(pnt(cx1 + a2, cz2), pnt(cx1 + a2, cz1));
  arc(pnt(cx1 + a2, cz1), pnt(cx1 + a2 * s, cz1 - a2 * s), pnt(l1, -h));
  line(pnt(l1, -h), pnt(0, -h));
  line(pnt(0, -h), pnt(0, h));  // start cap
  BRepBuilderAPI_MakeFace face(wire.Wire(), true);
  if (!face.IsDone()) throw std::runtime_error("cannot make the bracket section");
  return face.Face();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: generate_samples <output folder>\n";
    return 2;
  }
  const fs::path out = argv[1];
  fs::create_directories(out);
  Message::DefaultMessenger()->ChangePrinters().Clear();
  STEPControl_Controller::Init();
  json expected = json::object();

  // 1. Cylinder patch: radius 50, 90 degrees, length 100. Flat: 25 pi x 100 rectangle.
  {
    const double r = 50, phi = M_PI / 2, l = 100;
    const TopoDS_Face face = face_of(new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), r), 0, phi, 0, l);
    write_step(face, out / "cylinder_patch.step");
    expected["cylinder_patch.step"] = {
        {"what", "cylinder patch, R 50 mm, 90 degrees, 100 mm long"}, {"kind", "surface"},
        {"area", r * phi * l}, {"boundary_loops", 1}, {"faces", 1},
        {"flat", {{"shape", "rectangle"}, {"width", r * phi}, {"height", l}}}};
  }
  // 2. Cone patch: half-angle 30 degrees, slant 50..100 from the apex, 120 degrees around.
  //    Flat: annular sector of radii 50 and 100 and angle 120 deg * sin 30 = 60 deg.
  {
    const double alpha = M_PI / 6, s1 = 50, s2 = 100, phi = 2 * M_PI / 3;
    const Handle(Geom_ConicalSurface) cone = new Geom_ConicalSurface(gp_Ax3(gp::XOY()), alpha, s1 * std::sin(alpha));
    const TopoDS_Face face = face_of(cone, 0, phi, 0, s2 - s1);
    write_step(face, out / "cone_patch.step");
    expected["cone_patch.step"] = {
        {"what", "cone patch, half-angle 30 deg, slant radii 50 and 100 mm, 120 deg around"}, {"kind", "surface"},
        {"area", 0.5 * phi * std::sin(alpha) * (s2 * s2 - s1 * s1)}, {"boundary_loops", 1}, {"faces", 1},
        {"flat", {{"shape", "annular sector"}, {"inner_radius", s1}, {"outer_radius", s2}, {"angle_deg", phi * std::sin(alpha) * 180 / M_PI}}}};
  }
  // 3. Z-bent sheet-metal bracket solid: t 2, inner radius 3, flanges 30 / 25 / 35, width
  //    40, two 90 degree bends turning opposite ways, a hole of diameter 8 in each end flange.
  //    Flat length = l1 + l2 + l3 + 2 (pi/2)(R + k t).
  {
    const double t = 2, r = 3, l1 = 30, l2 = 25, l3 = 35, w = 40, hole = 4;
    const TopoDS_Face section = z_section(l1, l2, l3, r, t);
    TopoDS_Shape solid = BRepPrimAPI_MakePrism(section, gp_Vec(0, w, 0)).Shape();
    const double rm = r + 0.5 * t, top = 2 * rm + l2;
    solid = cut_holes_z(solid, {{l1 / 2, w / 2, hole}}, -5, 10);
    solid = cut_holes_z(solid, {{l1 + 2 * rm + l3 / 2, w / 2, hole}}, top - 5, 10);
    write_step(solid, out / "bracket_z.step");
    json flat_length = json::object();
    double area_k = 0.0;
    for (const double k : {0.3, 0.5}) {
      const double length = l1 + l2 + l3 + 2 * (M_PI / 2) * (r + k * t);
      flat_length[k == 0.5 ? "k0.5" : "k0.3"] = length;
      if (k == 0.5) area_k = w * length - 2 * M_PI * hole * hole;
    }
    expected["bracket_z.step"] = {
        {"what", "Z-bent sheet-metal bracket solid, t 2, inner radius 3, flanges 30/25/35, width 40, two 8 mm holes"},
        {"kind", "sheet solid"}, {"thickness", t}, {"inner_radius", r}, {"bend_angle_deg", 90}, {"bends", 2},
        {"flanges", {l1, l2, l3}}, {"width", w}, {"hole_diameter", 2 * hole}, {"holes", 2},
        {"flat_length", flat_length}, {"neutral_area_k0.5", area_k},
        {"neutral_area_k0.3", w * flat_length["k0.3"].get<double>() - 2 * M_PI * hole * hole},
        {"boundary_loops", 3}, {"solid_area", area_of(solid)}};
  }
  // 4. Doubly curved B-spline panel 200 x 150 with two round holes, as STEP and IGES. No
  //    closed-form area: the exact B-rep area (OpenCASCADE surface integration) is recorded.
  {
    TColgp_Array2OfPnt grid(1, 9, 1, 7);
    for (int i = 1; i <= 9; ++i) {
      for (int j = 1; j <= 7; ++j) {
        const double x = -100 + 200.0 * (i - 1) / 8, y = -75 + 150.0 * (j - 1) / 6;
        grid(i, j) = gp_Pnt(x, y, 40 - 0.0025 * x * x - 0.003 * y * y + 0.0008 * x * y);
      }
    }
    const Handle(Geom_BSplineSurface) surface = GeomAPI_PointsToBSplineSurface(grid, 3, 3, GeomAbs_C2, 1e-6).Surface();
    double u0, u1, v0, v1;
    surface->Bounds(u0, u1, v0, v1);
    const TopoDS_Shape panel = cut_holes_z(face_of(surface, u0, u1, v0, v1), {{-45, 10, 12}, {50, -20, 8}}, -50, 200);
    write_step(panel, out / "bspline_panel.step");
    write_iges(panel, out / "bspline_panel.igs");
    const json entry = {{"what", "doubly curved B-spline panel 200 x 150 mm with holes of diameter 24 and 16"},
                        {"kind", "surface"}, {"area", area_of(panel)}, {"boundary_loops", 3}, {"faces", 1}};
    expected["bspline_panel.step"] = entry;
    expected["bspline_panel.igs"] = entry;
  }
  // 5. Closed tube: full cylinder R 30, length 80, no caps: two boundary loops, no blank
  //    without a seam cut. Flat (after a cut along a generatrix): 60 pi x 80 rectangle.
  {
    const double r = 30, l = 80;
    const TopoDS_Face face = face_of(new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), r), 0, 2 * M_PI, 0, l);
    write_step(face, out / "closed_tube.step");
    expected["closed_tube.step"] = {{"what", "closed tube, R 30 mm, 80 mm long, open ends"}, {"kind", "surface"},
                                    {"area", 2 * M_PI * r * l}, {"boundary_loops", 2}, {"faces", 1},
                                    {"flat", {{"shape", "rectangle"}, {"width", 2 * M_PI * r}, {"height", l}}}};
  }
  // 6. Multi-face shell: a U-channel of two 40 mm walls and a half cylinder R 20, 60 long,
  //    written as three separate faces (not sewn). Flat: (80 + 20 pi) x 60 rectangle.
  {
    const double r = 20, wall = 40, l = 60;
    BRep_Builder builder;
    TopoDS_Compound compound;
    builder.MakeCompound(compound);
    // The half cylinder (axis y) spans x in [-r, r] below z = 0; walls rise from its ends.
    builder.Add(compound, face_of(new Geom_CylindricalSurface(gp_Ax3(gp::Origin(), gp::DY(), gp::DX()), r), 0, M_PI, 0, l));
    builder.Add(compound, face_of(new Geom_Plane(gp_Ax3(gp_Pnt(r, 0, 0), gp::DX(), gp::DY())), 0, l, 0, wall));
    builder.Add(compound, face_of(new Geom_Plane(gp_Ax3(gp_Pnt(-r, 0, 0), gp::DX(), gp::DY())), 0, l, 0, wall));
    write_step(compound, out / "u_channel_faces.step");
    expected["u_channel_faces.step"] = {
        {"what", "U-channel: half cylinder R 20 plus two 40 mm walls, 60 long, three unsewn faces"}, {"kind", "surface"},
        {"area", (2 * wall + M_PI * r) * l}, {"boundary_loops", 1}, {"faces", 3},
        {"flat", {{"shape", "rectangle"}, {"width", 2 * wall + M_PI * r}, {"height", l}}}};
  }
  // 7. A plate written in inches: 4 in x 2 in with a 1 in hole (101.6 x 50.8 mm, 25.4 mm).
  {
    const double a = 101.6, b = 50.8, r = 12.7;
    const TopoDS_Shape plate = cut_holes_z(face_of(new Geom_Plane(gp_Ax3(gp::XOY())), 0, a, 0, b), {{a / 2, b / 2, r}}, -5, 10);
    write_step(plate, out / "plate_inch.step", "INCH");
    expected["plate_inch.step"] = {{"what", "flat plate 4 x 2 in with a 1 in hole, file unit inch"}, {"kind", "surface"},
                                   {"file_unit", "INCH"}, {"area", a * b - M_PI * r * r}, {"boundary_loops", 2},
                                   {"faces", 1}, {"bbox_mm", {a, b, 0.0}}};
  }
  // 8. A block: a solid that is not a sheet, to be refused.
  {
    write_step(BRepPrimAPI_MakeBox(40, 30, 20).Shape(), out / "block.step");
    expected["block.step"] = {{"what", "40 x 30 x 20 mm block, not a sheet"}, {"kind", "block"}};
  }

  std::ofstream(out / "expected.json") << expected.dump(2) << "\n";
  std::cout << "wrote " << expected.size() << " samples to " << out << "\n";
  return 0;
}
