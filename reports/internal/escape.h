// The one escaper of the rendered reports: text taken from report.json made safe for the HTML
// page, the JUnit XML and the Markdown comment, each mode with exactly the output its renderer
// has always written (so rendered files stay byte-identical). Standard library only.
#pragma once

#include <string>
#include <string_view>

namespace ccert::reports::internal {

/// Where escaped text is placed.
enum class Escaping {
  /// HTML and SVG text and quoted attributes: & < > " ' become &amp; &lt; &gt; &quot; &#39;.
  kHtml,
  /// XML 1.0 character data: & < > become entities, a carriage return &#13; (a parser drops a
  /// literal one before a line feed); quotes, tabs and line feeds stay literal.
  kXmlText,
  /// XML 1.0 quoted attributes: & < > " ' become &amp; &lt; &gt; &quot; &apos;, and line feed,
  /// carriage return and tab character references (a parser folds literal ones to spaces).
  kXmlAttribute,
  /// GitHub Markdown text: the ASCII punctuation GFM can read as markup (\ ` * _ [ ] < > | ~ &
  /// #) gets a backslash, except an underscore between two ASCII letters or digits (never
  /// emphasis, so F_P stays readable); line breaks become spaces so a field stays one line.
  kMarkdown,
};

/// `text` escaped for `mode`. The XML modes also replace what XML 1.0 cannot hold at all, even
/// as a reference (C0 controls other than tab, line feed and carriage return; U+FFFE, U+FFFF),
/// by U+FFFD. Every other byte passes through, so valid UTF-8 stays valid UTF-8.
std::string Escape(std::string_view text, Escaping mode);

/// A Markdown code span that shows `text` literally: the fence is one backtick longer than the
/// longest run of backticks inside, padded with a space when `text` starts or ends with one.
/// Pipes are escaped (GitHub splits table cells on them even in code spans) and line breaks
/// become spaces. "` `" for empty text.
std::string MarkdownCode(std::string_view text);

}  // namespace ccert::reports::internal
