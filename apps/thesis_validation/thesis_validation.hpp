// The numbers of docs/validation.md: the thesis robots under the thesis and
// rigid models, the Euler-vs-CVODE distance, thesis Table 3.1 (drop test), and
// the thesis's modelling differences switched off one at a time. Regenerated
// by `thesis_validation` (apps/thesis_validation/main.cpp, driven by
// scripts/validation.py) and checked against the document by
// tests/apps/thesis_validation_test.cpp.
#pragma once

#include <string>

namespace stepsynth {

/// The Markdown tables of docs/validation.md (the text between its
/// "<!-- validation:begin -->" and "<!-- validation:end -->" markers).
/// `examples_dir` holds thesis_final.toml and thesis_prelim.toml. When
/// `csv_dir` is not empty, the theta(t) / delta(t) trajectories of both models
/// on both robots are written there (one CSV per run) for the plots.
std::string ThesisValidationTables(const std::string& examples_dir, const std::string& csv_dir = "");

}  // namespace stepsynth
