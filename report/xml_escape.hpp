// Escaping text for HTML and SVG (XML) documents: one rule for both writers.
#pragma once

#include <string>
#include <string_view>

namespace stepsynth {

/// `text` with &, <, > and " replaced by their entities.
inline std::string XmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

}  // namespace stepsynth
