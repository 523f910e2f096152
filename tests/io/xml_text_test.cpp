// XmlAttribute: any text becomes a well-formed attribute value that cannot
// end the attribute or the tag (io/xml_text.hpp).
#include "io/xml_text.hpp"

#include <string>

#include <gtest/gtest.h>

namespace stepsynth {
namespace {

TEST(XmlText, EscapesTheMarkupCharacters) {
  EXPECT_EQ(XmlAttribute(R"(a"b'c<d>e&f)"), "a&quot;b&apos;c&lt;d&gt;e&amp;f");
  EXPECT_EQ(XmlAttribute("x\"><include file=\"/etc/passwd\"/><mujoco model=\""),
            "x&quot;&gt;&lt;include file=&quot;/etc/passwd&quot;/&gt;&lt;mujoco model=&quot;");
}

TEST(XmlText, KeepsUtf8AndWhitespaceAndReplacesWhatXmlForbids) {
  EXPECT_EQ(XmlAttribute("Gr\xC3\xBC\xC3\x9F" "e \xE2\x82\xAC"), "Gr\xC3\xBC\xC3\x9F" "e \xE2\x82\xAC");
  EXPECT_EQ(XmlAttribute("a\tb\nc\rd"), "a&#9;b&#10;c&#13;d");
  const std::string fffd = "\xEF\xBF\xBD";
  EXPECT_EQ(XmlAttribute(std::string("a\0b", 3)), "a" + fffd + "b");
  EXPECT_EQ(XmlAttribute("\x01\x1f"), fffd + fffd);
  EXPECT_EQ(XmlAttribute("\xff"), fffd);                 // not UTF-8
  EXPECT_EQ(XmlAttribute("\xC0\xAF"), fffd + fffd);      // overlong '/'
  EXPECT_EQ(XmlAttribute("\xED\xA0\x80"), fffd);         // a surrogate
  EXPECT_EQ(XmlAttribute("\xEF\xBF\xBE"), fffd);         // U+FFFE
  EXPECT_EQ(XmlAttribute("\xE2\x82"), fffd + fffd);      // truncated
}

}  // namespace
}  // namespace stepsynth
