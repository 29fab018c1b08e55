// Diagnostics stay readable and bounded on hostile input: a huge source line is shown as a
// window around the column with the caret under the same character, and Format prints the
// first kMaxDiagnosticsShown diagnostics, then how many more there are.
#include "model/diagnostics.h"

#include <gtest/gtest.h>

#include <string>

namespace ccert::model {
namespace {

TEST(Diagnostics, AShortLineIsShownWholeWithTheCaretAtTheColumn) {
  Diagnostics d;
  d.Error({"case.yaml", 12, 15}, "limits.velocity must be > 0, got -1.5", "  velocity: \t -1.5");
  EXPECT_EQ(d.Format(),
            "case.yaml:12:15: error: limits.velocity must be > 0, got -1.5\n"
            "      velocity: \t -1.5\n"
            "                \t ^\n");
}

TEST(Diagnostics, AHugeLineIsClippedAroundTheColumn) {
  std::string line(100000, 'a');
  line[50000] = 'X';
  Diagnostics d;
  d.Error({"big.yaml", 1, 50001}, "bad value", line);
  ASSERT_EQ(d.items().size(), 1u);
  const Diagnostic& item = d.items()[0];
  EXPECT_LE(item.source_line.size(), kMaxSourceLineShown);
  EXPECT_EQ(item.source_line.substr(0, 3), "...");
  EXPECT_EQ(item.source_line.substr(item.source_line.size() - 3), "...");
  ASSERT_GE(item.caret_index, 0);
  EXPECT_EQ(item.source_line[static_cast<size_t>(item.caret_index)], 'X');
  // The caret line puts ^ under the X; the location still names the real column.
  const std::string text = d.Format();
  EXPECT_EQ(text.rfind("big.yaml:1:50001: error: bad value\n", 0), 0u);
  const size_t shown = text.find('\n') + 1, caret = text.find('\n', shown) + 1;
  EXPECT_EQ(text.find('X', shown) - shown, text.find('^', caret) - caret);
  // Near the start and the end of the line the window stays inside it.
  Diagnostics ends;
  ends.Error({"big.yaml", 1, 1}, "first", line);
  ends.Error({"big.yaml", 1, 100000}, "last", line);
  EXPECT_NE(ends.items()[0].source_line.substr(0, 3), "...");
  EXPECT_EQ(ends.items()[0].caret_index, 0);
  EXPECT_EQ(ends.items()[1].source_line.back(), 'a');
  EXPECT_EQ(static_cast<size_t>(ends.items()[1].caret_index),
            ends.items()[1].source_line.size() - 1);
}

TEST(Diagnostics, FormatShowsTheFirstFiftyThenHowManyMore) {
  Diagnostics d;
  for (int i = 0; i < 1000; ++i) d.Error({"case.yaml", i + 1, 1}, "bad " + std::to_string(i));
  d.Warning({"case.yaml", 1, 1}, "odd");
  EXPECT_EQ(d.error_count(), 1000);
  const std::string text = d.Format();
  EXPECT_NE(text.find("case.yaml:50:1: error: bad 49\n"), std::string::npos);
  EXPECT_EQ(text.find("bad 50\n"), std::string::npos);
  EXPECT_NE(text.find("... and 951 more diagnostics (1000 errors in all)\n"), std::string::npos)
      << text.substr(text.size() - 200);
}

// Reports and report.json need valid UTF-8: the first bad byte is located by line and byte
// column; valid multi-byte text (names in any script) passes.
TEST(FirstInvalidUtf8, LocatesTheFirstInvalidByteAndAcceptsValidText) {
  EXPECT_EQ(FirstInvalidUtf8("name: joint \xC3\xA9l\xC3\xA9ment \xE2\x9C\x93 \xF0\x9F\xA4\x96\n"),
            std::make_pair(0, 0));
  EXPECT_EQ(FirstInvalidUtf8("a\nname: \"bad\xFF\"\n"), std::make_pair(2, 11));
  EXPECT_EQ(FirstInvalidUtf8("\xC0\x80"), std::make_pair(1, 1));          // overlong NUL
  EXPECT_EQ(FirstInvalidUtf8("x\xED\xA0\x80"), std::make_pair(1, 2));     // a surrogate
  EXPECT_EQ(FirstInvalidUtf8("\xF4\x90\x80\x80"), std::make_pair(1, 1));  // above U+10FFFF
  EXPECT_EQ(FirstInvalidUtf8("ok \xE2\x9C"), std::make_pair(1, 4));       // truncated
}

}  // namespace
}  // namespace ccert::model
