#include "occt_products.hpp"

#include <Interface_InterfaceModel.hxx>
#include <Quantity_Color.hxx>
#include <STEPConstruct_Styles.hxx>
#include <StepBasic_Product.hxx>
#include <StepBasic_ProductDefinition.hxx>
#include <StepBasic_ProductDefinitionFormation.hxx>
#include <StepBasic_ProductDefinitionRelationship.hxx>
#include <StepRepr_CharacterizedDefinition.hxx>
#include <StepRepr_DescriptiveRepresentationItem.hxx>
#include <StepRepr_MaterialDesignation.hxx>
#include <StepRepr_ProductDefinitionShape.hxx>
#include <StepRepr_PropertyDefinition.hxx>
#include <StepRepr_PropertyDefinitionRepresentation.hxx>
#include <StepRepr_Representation.hxx>
#include <StepRepr_RepresentedDefinition.hxx>
#include <StepVisual_Colour.hxx>
#include <StepVisual_StyledItem.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TransferBRep.hxx>
#include <Transfer_TransientProcess.hxx>
#include <XSControl_TransferReader.hxx>
#include <XSControl_WorkSession.hxx>
#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <utility>

namespace blankflat::cad_detail {

namespace {

std::string text_of(const Handle(TCollection_HAsciiString) & text) {
  if (text.IsNull()) return {};
  const std::string s = text->ToCString();
  // OpenCASCADE's writer names a product it was given no name for so; no designer did.
  return s.rfind("Open CASCADE STEP translator ", 0) == 0 ? std::string() : s;
}

// The product definition a characterized definition is of (itself, or the shape of one), or null.
Handle(StepBasic_ProductDefinition) product_of(const StepRepr_CharacterizedDefinition& of) {
  if (!of.ProductDefinition().IsNull()) return of.ProductDefinition();
  const Handle(StepRepr_ProductDefinitionShape) shape = of.ProductDefinitionShape();
  if (shape.IsNull()) return {};
  return shape->Definition().ProductDefinition();
}

// Each product definition's material: a material designation, or a property 'material name'
// represented by a descriptive item (as OpenCASCADE's and some CAD systems' writers give it).
std::map<const Standard_Transient*, std::string> materials_of(
    const Handle(Interface_InterfaceModel) & model) {
  std::map<const Standard_Transient*, std::string> materials;
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(Standard_Transient) entity = model->Value(i);
    if (const auto designation = Handle(StepRepr_MaterialDesignation)::DownCast(entity)) {
      const Handle(StepBasic_ProductDefinition) of = product_of(designation->OfDefinition());
      if (!of.IsNull()) materials[of.get()] = text_of(designation->Name());
      continue;
    }
    const auto property = Handle(StepRepr_PropertyDefinitionRepresentation)::DownCast(entity);
    if (property.IsNull()) continue;
    const Handle(StepRepr_PropertyDefinition) definition =
        property->Definition().PropertyDefinition();
    const Handle(StepRepr_Representation) used = property->UsedRepresentation();
    if (definition.IsNull() || used.IsNull() || used->Name().IsNull() ||
        std::string(used->Name()->ToCString()) != "material name" || used->NbItems() < 1)
      continue;
    const auto item = Handle(StepRepr_DescriptiveRepresentationItem)::DownCast(used->ItemsValue(1));
    const Handle(StepBasic_ProductDefinition) of = product_of(definition->Definition());
    if (!item.IsNull() && !of.IsNull()) materials[of.get()] = text_of(item->Name());
  }
  return materials;
}

// "#rrggbb" of a colour, in sRGB as a drawing shows it.
std::string hex_of(const Quantity_Color& colour) {
  double r = 0, g = 0, b = 0;
  colour.Values(r, g, b, Quantity_TOC_sRGB);
  const auto byte = [](double x) { return std::clamp(static_cast<int>(x * 255.0 + 0.5), 0, 255); };
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", byte(r), byte(g), byte(b));
  return text;
}

// Gives each product of `map` the surface colour of the first styled item of the file that
// colours one of its solids (STEP's presentation styles, as `reader` transferred them).
void colour_products(STEPControl_Reader& reader, const Handle(Transfer_TransientProcess) & process,
                     ProductMap& map) {
  STEPConstruct_Styles styles(reader.WS());
  if (!styles.LoadStyles()) return;
  for (int i = 1; i <= styles.NbStyles(); ++i) {
    const Handle(StepVisual_StyledItem) style = styles.Style(i);
    Handle(StepVisual_Colour) surface, boundary, curve, render;
    double transparency = 0.0;
    bool component = false;
    Quantity_Color colour;
    if (style.IsNull() ||
        !styles.GetColors(style, surface, boundary, curve, render, transparency, component) ||
        surface.IsNull() || !STEPConstruct_Styles::DecodeColor(surface, colour))
      continue;
    const Handle(Standard_Transient) item = style->ItemAP242().Value();
    if (item.IsNull() || !process->IsBound(item)) continue;
    const TopoDS_Shape shape = TransferBRep::ShapeResult(process, process->Find(item));
    if (shape.IsNull()) continue;
    for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) {
      const int product = map.find(ex.Current()).first;
      if (product < 0) continue;
      std::string& known = map.products[static_cast<size_t>(product)].colour;
      if (known.empty()) known = hex_of(colour);
    }
  }
}

}  // namespace

std::pair<int, int> ProductMap::find(const TopoDS_Shape& solid) const {
  const TopoDS_Shape key = solid.Located(TopLoc_Location());
  if (!solid_of.IsBound(key)) return {-1, 0};
  const int packed = solid_of.Find(key);
  return {packed / kSolidsPerProduct, packed % kSolidsPerProduct};
}

ProductMap read_products(STEPControl_Reader& reader) {
  ProductMap map;
  const Handle(Interface_InterfaceModel) model = reader.Model();
  const Handle(Transfer_TransientProcess) process =
      reader.WS()->TransferReader()->TransientProcess();
  if (model.IsNull() || process.IsNull()) return map;
  const auto material_of = materials_of(model);
  struct Definition {
    Product product;
    TopoDS_Shape shape;
    bool assembly = false;  // it uses other products: their solids are theirs, not its own
  };
  std::set<const Standard_Transient*> assemblies;
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const auto usage = Handle(StepBasic_ProductDefinitionRelationship)::DownCast(model->Value(i));
    if (!usage.IsNull() && !usage->RelatingProductDefinition().IsNull())
      assemblies.insert(usage->RelatingProductDefinition().get());
  }
  std::vector<Definition> definitions;
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(StepBasic_ProductDefinition) definition =
        Handle(StepBasic_ProductDefinition)::DownCast(model->Value(i));
    if (definition.IsNull()) continue;
    if (!process->IsBound(definition)) continue;
    const TopoDS_Shape shape = TransferBRep::ShapeResult(process, process->Find(definition));
    if (shape.IsNull()) continue;
    Product product;
    const Handle(StepBasic_ProductDefinitionFormation) formation = definition->Formation();
    if (!formation.IsNull() && !formation->OfProduct().IsNull())
      product.name = text_of(formation->OfProduct()->Name());
    const auto material = material_of.find(definition.get());
    if (material != material_of.end()) product.material = material->second;
    TopTools_IndexedMapOfShape solids;
    for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next())
      solids.Add(ex.Current().Located(TopLoc_Location()));
    product.solids = solids.Extent();
    if (product.solids > 0)
      definitions.push_back({product, shape, assemblies.count(definition.get()) > 0});
  }
  // An assembly's shape holds its parts' solids too: a part owns a solid before an assembly,
  // and the part with the fewest solids before another.
  std::stable_sort(
      definitions.begin(), definitions.end(), [](const Definition& a, const Definition& b) {
        return std::pair(a.assembly, a.product.solids) < std::pair(b.assembly, b.product.solids);
      });
  for (Definition& definition : definitions) {
    const int index = static_cast<int>(map.products.size());
    int place = 0;
    for (TopExp_Explorer ex(definition.shape, TopAbs_SOLID); ex.More(); ex.Next()) {
      const TopoDS_Shape key = ex.Current().Located(TopLoc_Location());
      if (map.solid_of.IsBound(key)) continue;
      map.solid_of.Bind(key, index * ProductMap::kSolidsPerProduct + place++);
    }
    if (place == 0) continue;  // an assembly: every solid is a part's
    definition.product.solids = place;
    map.products.push_back(definition.product);
  }
  colour_products(reader, process, map);
  return map;
}

}  // namespace blankflat::cad_detail
