// docs/validation.md's tables must be what ThesisValidationTables() computes
// now: every number between its markers is compared (relative 1e-6 or 1 in
// the last printed digit). On a deliberate change, regenerate the document with
// `python3 scripts/validation.py --write` and review the diff.
#include "apps/thesis_validation/thesis_validation.hpp"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

std::string Block(const std::string& text) {
  const std::string b = "<!-- validation:begin -->\n", e = "<!-- validation:end -->";
  const size_t i = text.find(b), j = text.find(e);
  if (i == std::string::npos || j == std::string::npos) return "";
  return text.substr(i + b.size(), j - i - b.size());
}

std::vector<std::string> Tokens(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

TEST(ThesisValidation, DocumentMatchesTheComputedTables) {
  std::ifstream in(STEPSYNTH_SOURCE_DIR "/docs/validation.md");
  ASSERT_TRUE(in) << "docs/validation.md missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = Block(text.str());
  ASSERT_FALSE(doc.empty()) << "no <!-- validation:begin/end --> block in docs/validation.md";
  const std::string now = ThesisValidationTables(STEPSYNTH_SOURCE_DIR "/examples");
  const auto a = Tokens(doc), b = Tokens(now);
  ASSERT_EQ(a.size(), b.size()) << "the tables changed shape; run python3 scripts/validation.py --write";
  const std::regex number(R"([-+]?[0-9]*\.?[0-9]+)");
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] == b[i]) continue;
    std::smatch ma, mb;
    const bool na = std::regex_match(a[i], ma, number), nb = std::regex_match(b[i], mb, number);
    ASSERT_TRUE(na && nb) << "token " << i << ": document '" << a[i] << "' vs now '" << b[i]
                          << "'; run python3 scripts/validation.py --write";
    const double x = std::stod(a[i]), y = std::stod(b[i]);
    const size_t dot = a[i].find('.');
    const double ulp = dot == std::string::npos ? 1.0 : std::pow(10.0, -double(a[i].size() - dot - 1));
    EXPECT_LE(std::fabs(x - y), std::max(1e-6 * std::fabs(x), 1.01 * ulp))
        << "drift at token " << i << ": document " << a[i] << ", now " << b[i]
        << "; run python3 scripts/validation.py --write";
  }
}

}  // namespace
}  // namespace stepsynth
