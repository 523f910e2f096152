// Text written into an XML document (the MJCF export, mujoco/mjcf_export.cpp).
#pragma once

#include <string>
#include <string_view>

namespace stepsynth {

/// `text` as the value of a double- or single-quoted XML attribute: & < > " '
/// escaped; tab, line feed and carriage return as character references (kept,
/// not normalised to spaces); every byte sequence that is not valid UTF-8 and
/// every code point XML 1.0 does not allow (C0 controls, U+FFFE, U+FFFF,
/// surrogates) replaced by U+FFFD. Whatever `text` holds, the result makes a
/// well-formed attribute value and can end neither the attribute nor the tag
/// (tests/io/xml_text_test.cpp; fuzz target "mjcf").
std::string XmlAttribute(std::string_view text);

}  // namespace stepsynth
