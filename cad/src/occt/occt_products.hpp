#pragma once
// Internal to cad/: the product structure of a STEP file, as the names, materials and colours
// of the solids its read gives. Read from the file's product definitions and the transfer's own
// record of what each became, as OpenCASCADE's XDE reads them, without XDE's document and the
// visualisation toolkits it loads (60 ms of every process's start).

#include <STEPControl_Reader.hxx>
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopoDS_Shape.hxx>
#include <string>
#include <vector>

namespace blankflat::cad_detail {

/// A part (a leaf product) as the file describes it.
struct Product {
  std::string name;      ///< the product's name; empty when the file gives none
  std::string material;  ///< the material's name; empty when the file gives none
  std::string colour;    ///< the surface colour of its solid as #rrggbb; empty when none
  int solids = 0;        ///< solids of the product's own shape
};

/// Which product each solid is of.
struct ProductMap {
  std::vector<Product> products;
  /// A product's solid, at no location, to {its product's index, its place among the product's
  /// solids from 0}, packed as index * kSolidsPerProduct + place.
  TopTools_DataMapOfShapeInteger solid_of;
  static constexpr int kSolidsPerProduct = 1 << 16;

  /// The product of `solid` (any instance of it) and the solid's place in it; {-1, 0} when
  /// none is known.
  std::pair<int, int> find(const TopoDS_Shape& solid) const;
};

/// Maps the solids of the parts to their products once `reader` has transferred the file's
/// roots: each product definition's shape, as the transfer bound it. A part owns a solid
/// before an assembly that uses it (through a next_assembly_usage_occurrence or another
/// product definition relationship), and of two, the one with fewer solids. Names
/// OpenCASCADE's own writer makes up ("Open CASCADE STEP translator ...") count as none.
ProductMap read_products(STEPControl_Reader& reader);

}  // namespace blankflat::cad_detail
