// The part options' fingerprint, which tells a batch which outputs are stale: every option the
// command line declares, given a value other than its default, must change it (else a rerun
// with that option keeps the old outputs); given its default, must not (else a rerun redoes
// everything for nothing). The options are taken from the command line's own declaration, so a
// new option is checked the day it is added.

#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <set>

#include "part_options.hpp"
#include "support.hpp"

using namespace blankflat;

namespace {

// The fingerprint of the part options `args` give, as the command line finishes them.
std::string fingerprint_of(const std::vector<std::string>& args) {
  CLI::App cli{"test"};
  app::PartOptions options;
  app::RawPartOptions raw;
  app::add_part_options(&cli, options, raw);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  cli.parse(reversed);
  app::finish_part_options(options, raw);
  return app::options_fingerprint(options, "test");
}

// Every part option the command line declares, by its long name.
std::vector<CLI::Option*> part_options() {
  static CLI::App cli{"test"};
  static app::PartOptions options;
  static app::RawPartOptions raw;
  static const bool added = (app::add_part_options(&cli, options, raw), true);
  (void)added;
  return cli.get_options([](CLI::Option* o) { return o->get_group() == "Part options"; });
}

}  // namespace

TEST_CASE("part options: each one changes the batch fingerprint, and its default given does not",
          "[cli][options]") {
  const std::filesystem::path dir = test::scratch_dir("part-options");
  std::ofstream(dir / "k.csv") << "r_over_t,k\n0.5,0.3\n3,0.45\n";
  std::ofstream(dir / "layers.json") << R"({"outline": "CUT"})";
  // A value other than the default for each option that takes one; flags are given bare.
  const std::map<std::string, std::vector<std::string>> other = {
      {"--faces", {"0,2"}},
      {"--bodies", {"1"}},
      {"--deflection", {"0.01"}},
      {"--angular-deflection", {"0.2"}},
      {"--max-edge", {"3"}},
      {"--sewing-tolerance", {"0.02"}},
      {"--thickness", {"2"}},
      {"--k-factor", {"0.4"}},
      {"--k-factor-table", {(dir / "k.csv").string()}},
      {"--side", {"inner"}},
      {"--forms", {"outline"}},
      {"--max-triangles", {"1000"}},
      {"--max-strain", {"10"}},
      {"--read-timeout", {"60"}},
      {"--holes", {"fill"}},
      {"--gap-tolerance", {"0.02"}},
      {"--cut-edges", {"4,9"}},
      {"--method", {"paper"}},
      {"--material", {"DC04"}},
      {"--restraint", {"5"}},
      {"--flc-margin", {"0.2"}},
      {"--poisson", {"0.25"}},
      {"--youngs-modulus", {"70000"}},
      {"--relaxation", {"0.5"}},
      {"--displacement-tolerance", {"0.001"}},
      {"--force-tolerance", {"0.01"}},
      {"--max-iterations", {"50"}},
      {"--tolerance", {"0.05"}},
      {"--dxf-version", {"R12"}},
      {"--orient", {"keep"}},
      {"--rolling-direction", {"1", "0", "0"}},
      {"--gap", {"20"}},
      {"--bend-lines", {"both"}},
      {"--layers", {(dir / "layers.json").string()}},
      {"--density", {"7850"}},
  };
  // Options that by design leave the outputs as they are (see resolved_options): a part read
  // within the time limit comes out the same, and one stopped by it is always redone.
  const std::set<std::string> kept = {"--read-timeout"};

  const std::string plain = fingerprint_of({});
  const std::vector<CLI::Option*> options = part_options();
  REQUIRE(options.size() > 40);
  for (const CLI::Option* option : options) {
    const std::string name = "--" + option->get_lnames().front();
    INFO(name);
    std::vector<std::string> args = {name};
    if (option->get_expected_max() > 0) {  // takes a value
      const auto value = other.find(name);
      if (value == other.end()) FAIL("no other value known for " << name << ": add one above");
      args.insert(args.end(), value->second.begin(), value->second.end());
    }
    if (kept.count(name)) {
      CHECK(fingerprint_of(args) == plain);
    } else {
      CHECK(fingerprint_of(args) != plain);
    }
    // Its default, given: the same options in effect.
    const std::string given_default = option->get_default_str();
    if (option->get_expected_max() > 0 && !given_default.empty() && given_default != "[]")
      CHECK(fingerprint_of({name, given_default}) == plain);
  }
}

TEST_CASE("part options: one option spelt two ways gives one fingerprint", "[cli][options]") {
  CHECK(fingerprint_of({"--rolling-direction", "1,0,0"}) ==
        fingerprint_of({"--rolling-direction", "1", "0", "0"}));
  CHECK(fingerprint_of({"--k-factor", "0.5"}) == fingerprint_of({}));
  CHECK(fingerprint_of({"--thickness", "auto"}) == fingerprint_of({}));
  CHECK(fingerprint_of({"--bodies", "1"}) != fingerprint_of({"--bodies", "2"}));
}
