#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"blankflat: flat blanks from 3D sheet surfaces"};
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
