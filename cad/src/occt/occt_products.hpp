#pragma once
// Internal to cad/: the product structure of a STEP file (OpenCASCADE's XDE), as names,
// materials and colours of the solids a plain read gives.

#include <STEPCAFControl_Reader.hxx>
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopoDS_Shape.hxx>
#include <string>
#include <vector>

namespace blankflat::cad_detail {

/// A part (a leaf product) as the file describes it.
struct Product {
  std::string name;      ///< the product's name; empty when the file gives none
  std::string material;  ///< the material's name; empty when the file gives none
  std::string colour;    ///< the surface colour as #rrggbb; empty when the file gives none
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

/// Transfers the roots of the file `reader` has read into an XDE document, then maps the
/// solids of its parts to their products. The shapes stay those of reader.ChangeReader() (the
/// same as a plain read's), so the file's face and edge numbering is unchanged.
ProductMap transfer_products(STEPCAFControl_Reader& reader);

}  // namespace blankflat::cad_detail
