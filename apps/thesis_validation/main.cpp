// thesis_validation: prints the tables of docs/validation.md (Markdown) and,
// with --csv DIR, writes the theta(t) / delta(t) trajectories for its plots.
// Run through scripts/validation.py (which also makes the plots and checks or
// rewrites the document):  thesis_validation [--examples DIR] [--csv DIR]
#include <cstdio>
#include <exception>
#include <string>

#include "apps/thesis_validation/thesis_validation.hpp"

int main(int argc, char** argv) {
  std::string examples = STEPSYNTH_SOURCE_DIR "/examples";
  std::string csv;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--examples" && i + 1 < argc) examples = argv[++i];
    else if (a == "--csv" && i + 1 < argc) csv = argv[++i];
    else {
      std::fprintf(stderr, "usage: thesis_validation [--examples DIR] [--csv DIR]\n");
      return 2;
    }
  }
  try {
    std::fputs(stepsynth::ThesisValidationTables(examples, csv).c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "thesis_validation: %s\n", e.what());
    return 1;
  }
  return 0;
}
