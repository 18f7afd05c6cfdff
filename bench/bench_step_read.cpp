// Reading STEP files with their product structure (OpenCASCADE's XDE, as blankflat reads) against
// the plain read without it (STEPControl_Reader, each root transferred): seconds per read, the
// median of several runs in one process, the two alternating so that the machine's load falls
// on both alike.
//
//   bench_step_read [runs] [file ...]   (default: the real brackets and sheet-metal parts)

#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Reader.hxx>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "occt_read.hpp"

namespace fs = std::filesystem;

namespace {

double plain_read(const fs::path& file) {
  const auto start = std::chrono::steady_clock::now();
  STEPControl_Reader reader;
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  if (reader.ReadFile(file.string().c_str()) != IFSelect_RetDone) return -1.0;
  for (int i = 1; i <= reader.NbRootsForTransfer(); ++i) reader.TransferOneRoot(i);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double products_read(const fs::path& file) {
  const auto start = std::chrono::steady_clock::now();
  const blankflat::cad_detail::ReadShape read = blankflat::cad_detail::read_shape(file);
  if (read.shape.IsNull()) return -1.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 9;
  std::vector<fs::path> files;
  for (int i = 2; i < argc; ++i) files.emplace_back(argv[i]);
  if (files.empty()) {
    const fs::path data = fs::path(__FILE__).parent_path().parent_path() / ".." / "shared" / "data";
    for (const char* folder : {"cad", "sheet_metal"}) {
      std::error_code ec;
      for (const auto& entry : fs::directory_iterator(data / folder, ec)) {
        const std::string name = entry.path().filename().string();
        if (entry.path().extension() == ".step" &&
            (name.find("mightyzap") == 0 || name.find("openamr") == 0))
          files.push_back(entry.path());
      }
    }
    std::sort(files.begin(), files.end());
  }
  const blankflat::cad_detail::OcctSession session(false);
  std::printf("%-44s %5s %10s %10s %7s\n", "file", "runs", "plain s", "XDE s", "ratio");
  std::vector<double> ratios;
  for (const fs::path& file : files) {
    std::vector<double> plain, products;
    plain_read(file);  // the first read of a file pays for the disk and the allocator
    for (int i = 0; i < runs; ++i) {
      plain.push_back(plain_read(file));
      products.push_back(products_read(file));
    }
    const double a = median(plain), b = median(products);
    ratios.push_back(b / a);
    std::printf("%-44s %5d %10.4f %10.4f %7.3f\n", file.filename().string().c_str(), runs, a, b,
                b / a);
    std::fflush(stdout);
  }
  if (!ratios.empty()) std::printf("median ratio %.3f\n", median(ratios));
  return 0;
}
