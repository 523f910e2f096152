#include "commands/result_text.hpp"

namespace stepsynth::commands {

std::string ResultText(const Result& result, UnitSystem units, bool full) {
  return full ? result.FullReport(units) : result.BriefReport(units);
}

}  // namespace stepsynth::commands
