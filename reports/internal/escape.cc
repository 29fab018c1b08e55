#include "reports/internal/escape.h"

#include <algorithm>
#include <cstddef>

namespace ccert::reports::internal {
namespace {

constexpr std::string_view kReplacementCharacter = "\xEF\xBF\xBD";  // U+FFFD

// What each mode writes for a character; nullptr: the character as it is.
struct Entity {
  char c;
  const char* html;
  const char* xml_text;
  const char* xml_attribute;
};

constexpr Entity kEntities[] = {
    {'&', "&amp;", "&amp;", "&amp;"},   {'<', "&lt;", "&lt;", "&lt;"},
    {'>', "&gt;", "&gt;", "&gt;"},      {'"', "&quot;", nullptr, "&quot;"},
    {'\'', "&#39;", nullptr, "&apos;"}, {'\n', nullptr, nullptr, "&#10;"},
    {'\r', nullptr, "&#13;", "&#13;"},  {'\t', nullptr, nullptr, "&#9;"},
};

const char* EntityOf(char c, Escaping mode) {
  for (const Entity& e : kEntities) {
    if (e.c != c) continue;
    switch (mode) {
      case Escaping::kHtml:
        return e.html;
      case Escaping::kXmlText:
        return e.xml_text;
      case Escaping::kXmlAttribute:
        return e.xml_attribute;
      case Escaping::kMarkdown:
        return nullptr;
    }
  }
  return nullptr;
}

// U+FFFE or U+FFFF (EF BF BE, EF BF BF) starts at text[i].
bool IsNonCharacterAt(std::string_view text, size_t i) {
  return text.substr(i, 2) == "\xEF\xBF" && i + 2 < text.size() &&
         (text[i + 2] == '\xBE' || text[i + 2] == '\xBF');
}

std::string EscapeXmlOrHtml(std::string_view text, Escaping mode) {
  const bool xml = mode != Escaping::kHtml;
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (xml && IsNonCharacterAt(text, i)) {
      out += kReplacementCharacter;
      i += 2;
    } else if (const char* entity = EntityOf(c, mode)) {
      out += entity;
    } else if (xml && static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') {
      out += kReplacementCharacter;
    } else {
      out += c;
    }
  }
  return out;
}

bool IsAsciiAlnum(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

constexpr std::string_view kMarkdownPunctuation = "\\`*_[]<>|~&#";

std::string EscapeMarkdown(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool intraword_underscore = c == '_' && i > 0 && i + 1 < text.size() &&
                                      IsAsciiAlnum(text[i - 1]) && IsAsciiAlnum(text[i + 1]);
    if (c == '\n' || c == '\r') {
      out += ' ';
    } else if (!intraword_underscore && kMarkdownPunctuation.find(c) != std::string_view::npos) {
      out += '\\';
      out += c;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string Escape(std::string_view text, Escaping mode) {
  return mode == Escaping::kMarkdown ? EscapeMarkdown(text) : EscapeXmlOrHtml(text, mode);
}

std::string MarkdownCode(std::string_view text) {
  std::string body;
  size_t run = 0, longest = 0;
  for (char c : text) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
    if (c == '\n' || c == '\r')
      body += ' ';
    else if (c == '|')
      body += "\\|";
    else
      body += c;
  }
  if (body.empty()) return "` `";
  const std::string fence(longest + 1, '`');
  const bool pad = body.front() == '`' || body.back() == '`';
  return fence + (pad ? " " : "") + body + (pad ? " " : "") + fence;
}

}  // namespace ccert::reports::internal
