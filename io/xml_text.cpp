#include "io/xml_text.hpp"

#include <cstdint>

namespace stepsynth {

namespace {

constexpr const char* kReplacement = "\xEF\xBF\xBD";  // U+FFFD

/// Decodes one UTF-8 code point at text[i] (advancing i); -1 if the bytes
/// there are not a valid, shortest encoding (i then advances by one byte).
long DecodeUtf8(std::string_view text, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b0 = byte(i);
  int length = 0;
  std::uint32_t cp = 0;
  if (b0 < 0x80) length = 1, cp = b0;
  else if ((b0 & 0xE0) == 0xC0) length = 2, cp = b0 & 0x1Fu;
  else if ((b0 & 0xF0) == 0xE0) length = 3, cp = b0 & 0x0Fu;
  else if ((b0 & 0xF8) == 0xF0) length = 4, cp = b0 & 0x07u;
  else {
    ++i;
    return -1;
  }
  if (i + length > text.size()) {
    ++i;
    return -1;
  }
  for (int k = 1; k < length; ++k) {
    const unsigned char b = byte(i + k);
    if ((b & 0xC0) != 0x80) {
      ++i;
      return -1;
    }
    cp = (cp << 6) | (b & 0x3Fu);
  }
  static constexpr std::uint32_t kLeast[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kLeast[length] || cp > 0x10FFFF) {
    ++i;
    return -1;
  }
  i += length;
  return static_cast<long>(cp);
}

/// XML 1.0's Char production.
bool IsXmlChar(long cp) {
  return cp == 0x9 || cp == 0xA || cp == 0xD || (cp >= 0x20 && cp <= 0xD7FF) || (cp >= 0xE000 && cp <= 0xFFFD) ||
         (cp >= 0x10000 && cp <= 0x10FFFF);
}

}  // namespace

std::string XmlAttribute(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t start = i;
    const long cp = DecodeUtf8(text, i);
    if (cp < 0 || !IsXmlChar(cp)) {
      out += kReplacement;
      continue;
    }
    switch (cp) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\t': out += "&#9;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default: out.append(text.substr(start, i - start));
    }
  }
  return out;
}

}  // namespace stepsynth
