// The one escaper of the rendered reports: every special character in every mode, the
// characters XML cannot hold, and ordinary UTF-8 passing through untouched.
#include "reports/internal/escape.h"

#include <gtest/gtest.h>

#include <string>

namespace ccert::reports::internal {
namespace {

const std::string kUtf8 =
    "F_P(joint1) \xC3\xA9 q\xCC\x87 \xE2\x9C\x85 \xF0\x9F\x94\xA7 \xEF\xBF\xBD";

TEST(Escape, HtmlReplacesTheFiveMarkupCharacters) {
  EXPECT_EQ(Escape("&<>\"'", Escaping::kHtml), "&amp;&lt;&gt;&quot;&#39;");
  EXPECT_EQ(Escape("a\nb\tc\rd\x01"
                   "e",
                   Escaping::kHtml),
            "a\nb\tc\rd\x01"
            "e");
  EXPECT_EQ(Escape("\xEF\xBF\xBE\xEF\xBF\xBF", Escaping::kHtml), "\xEF\xBF\xBE\xEF\xBF\xBF");
}

TEST(Escape, XmlTextReplacesMarkupAndCarriageReturnButKeepsQuotesAndLineBreaks) {
  EXPECT_EQ(Escape("&<>\"'", Escaping::kXmlText), "&amp;&lt;&gt;\"'");
  EXPECT_EQ(Escape("a\nb\tc\rd", Escaping::kXmlText), "a\nb\tc&#13;d");
}

TEST(Escape, XmlAttributeReplacesMarkupQuotesAndWhiteSpaceAParserWouldFold) {
  EXPECT_EQ(Escape("&<>\"'", Escaping::kXmlAttribute), "&amp;&lt;&gt;&quot;&apos;");
  EXPECT_EQ(Escape("a\nb\tc\rd", Escaping::kXmlAttribute), "a&#10;b&#9;c&#13;d");
}

TEST(Escape, XmlReplacesWhatXmlCannotHoldByTheReplacementCharacter) {
  for (Escaping mode : {Escaping::kXmlText, Escaping::kXmlAttribute}) {
    EXPECT_EQ(Escape(std::string("a\0b", 3), mode),
              "a\xEF\xBF\xBD"
              "b");
    std::string five_replacements;
    for (int i = 0; i < 5; ++i) five_replacements += "\xEF\xBF\xBD";
    EXPECT_EQ(Escape("\x01\x08\x0B\x0C\x1F", mode), five_replacements);
    EXPECT_EQ(Escape("x\xEF\xBF\xBEy\xEF\xBF\xBFz", mode), "x\xEF\xBF\xBDy\xEF\xBF\xBDz");
    EXPECT_EQ(Escape("\xEF\xBF", mode), "\xEF\xBF");  // truncated: not U+FFFE, passes
  }
}

TEST(Escape, MarkdownBackslashesThePunctuationGfmReadsAsMarkup) {
  EXPECT_EQ(Escape("\\`*_[]<>|~&#", Escaping::kMarkdown), "\\\\\\`\\*\\_\\[\\]\\<\\>\\|\\~\\&\\#");
  EXPECT_EQ(Escape("a\nb\rc\td\"e'f", Escaping::kMarkdown), "a b c\td\"e'f");
}

TEST(Escape, MarkdownKeepsAnUnderscoreBetweenLettersOrDigits) {
  EXPECT_EQ(Escape("F_P and q_2", Escaping::kMarkdown), "F_P and q_2");
  EXPECT_EQ(Escape("_a a_ a__b \xC3\xA9_x", Escaping::kMarkdown),
            "\\_a a\\_ a\\_\\_b \xC3\xA9\\_x");
}

TEST(Escape, OrdinaryUtf8PassesThroughEveryMode) {
  for (Escaping mode :
       {Escaping::kHtml, Escaping::kXmlText, Escaping::kXmlAttribute, Escaping::kMarkdown})
    EXPECT_EQ(Escape(kUtf8, mode), kUtf8);
  EXPECT_EQ(Escape("", Escaping::kHtml), "");
}

TEST(MarkdownCode, FencesTextWithOneBacktickMoreThanItsLongestRun) {
  EXPECT_EQ(MarkdownCode("F_P(j1)"), "`F_P(j1)`");
  EXPECT_EQ(MarkdownCode("a`b``c"), "```a`b``c```");
  EXPECT_EQ(MarkdownCode("`x"), "`` `x ``");
  EXPECT_EQ(MarkdownCode("a|b\nc\rd<&>"), "`a\\|b c d<&>`");
  EXPECT_EQ(MarkdownCode(""), "` `");
  EXPECT_EQ(MarkdownCode(kUtf8), "`" + kUtf8 + "`");
}

}  // namespace
}  // namespace ccert::reports::internal
