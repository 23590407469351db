#pragma once
// The probes' command line (CLI11): the grain count and how many passes or steps, each positive.
// A bad value exits 2 with CLI11's message, before anything is measured.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdlib>
#include <limits>
#include <string>

namespace imd::probe {

struct Options {
  std::size_t n = 36070;  // the paper's N at phi 0.30
  long repeats = 0;       // passes or steps
};

// `what`: the probe's one-line description; `repeats_name`: "passes" or "steps".
inline Options parse_options(int argc, char** argv, const std::string& what, const std::string& repeats_name,
                             long repeats_default) {
  CLI::App app{what};
  Options o;
  o.repeats = repeats_default;
  app.add_option("--n", o.n, "particles")->check(CLI::Range(1, 100000000))->capture_default_str();
  app.add_option("--" + repeats_name, o.repeats, repeats_name + " to time or count")
      ->check(CLI::Range(1L, std::numeric_limits<long>::max()))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; bad input exits 2, the project's code for it (errors.hpp).
    std::exit(app.exit(e) == 0 ? 0 : 2);
  }
  return o;
}

}  // namespace imd::probe
