#include "occt_products.hpp"

#include <Quantity_Color.hxx>
#include <TCollection_AsciiString.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDataStd_TreeNode.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <XCAFDoc.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_MaterialTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <cstdio>

namespace blankflat::cad_detail {

namespace {

std::string name_of(const TDF_Label& label) {
  Handle(TDataStd_Name) name;
  if (!label.FindAttribute(TDataStd_Name::GetID(), name)) return {};
  const std::string text = TCollection_AsciiString(name->Get()).ToCString();
  // OpenCASCADE's writer names a product it was given no name for so; no designer did.
  return text.rfind("Open CASCADE STEP translator ", 0) == 0 ? std::string() : text;
}

std::string material_of(const TDF_Label& label, const Handle(XCAFDoc_MaterialTool) & materials) {
  Handle(TDataStd_TreeNode) node;
  if (!label.FindAttribute(XCAFDoc::MaterialRefGUID(), node) || !node->HasFather()) return {};
  Handle(TCollection_HAsciiString) name, description, density_name, density_type;
  double density = 0.0;
  if (!materials->GetMaterial(node->Father()->Label(), name, description, density, density_name,
                              density_type) ||
      name.IsNull())
    return {};
  return name->ToCString();
}

std::string colour_of(const TDF_Label& label, const Handle(XCAFDoc_ColorTool) & colours) {
  Quantity_Color colour;
  if (!colours->GetColor(label, XCAFDoc_ColorSurf, colour) &&
      !colours->GetColor(label, XCAFDoc_ColorGen, colour))
    return {};
  // sRGB, as a drawing shows it
  double r = 0, g = 0, b = 0;
  colour.Values(r, g, b, Quantity_TOC_sRGB);
  const auto byte = [](double x) { return static_cast<int>(x * 255.0 + 0.5); };
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", byte(r), byte(g), byte(b));
  return text;
}

}  // namespace

std::pair<int, int> ProductMap::find(const TopoDS_Shape& solid) const {
  const TopoDS_Shape key = solid.Located(TopLoc_Location());
  if (!solid_of.IsBound(key)) return {-1, 0};
  const int packed = solid_of.Find(key);
  return {packed / kSolidsPerProduct, packed % kSolidsPerProduct};
}

ProductMap transfer_products(STEPCAFControl_Reader& reader) {
  ProductMap map;
  reader.SetNameMode(true);
  reader.SetColorMode(true);
  reader.SetMatMode(true);
  reader.SetLayerMode(false);
  reader.SetPropsMode(false);
  reader.SetGDTMode(false);
  reader.SetSHUOMode(false);
  reader.SetViewMode(false);
  Handle(TDocStd_Document) document = new TDocStd_Document("BinXCAF");
  // False when nothing translated: the caller finds no shape and says why.
  if (!reader.Transfer(document)) return map;
  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(document->Main());
  const Handle(XCAFDoc_MaterialTool) materials =
      XCAFDoc_DocumentTool::MaterialTool(document->Main());
  const Handle(XCAFDoc_ColorTool) colours = XCAFDoc_DocumentTool::ColorTool(document->Main());
  TDF_LabelSequence labels;
  shapes->GetShapes(labels);
  for (const TDF_Label& label : labels) {
    if (XCAFDoc_ShapeTool::IsAssembly(label)) continue;
    const TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(label);
    if (shape.IsNull()) continue;
    Product product{name_of(label), material_of(label, materials), colour_of(label, colours), 0};
    const int index = static_cast<int>(map.products.size());
    for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) {
      const TopoDS_Shape key = ex.Current().Located(TopLoc_Location());
      if (map.solid_of.IsBound(key)) continue;
      map.solid_of.Bind(key, index * ProductMap::kSolidsPerProduct + product.solids);
      ++product.solids;
    }
    if (product.solids > 0) map.products.push_back(product);
  }
  return map;
}

}  // namespace blankflat::cad_detail
