#include "model/diagnostics.h"

#include <algorithm>
#include <charconv>
#include <cstdio>

namespace ccert::model {
namespace {

const char* SeverityName(Severity severity) {
  switch (severity) {
    case Severity::kError:
      return "error";
    case Severity::kWarning:
      return "warning";
    case Severity::kNote:
      return "note";
  }
  return "error";
}

// A long source line cut to a window around the diagnostic's column.
void ClipSourceLine(Diagnostic& d) {
  if (d.source_line.size() <= kMaxSourceLineShown) return;
  constexpr size_t kBefore = 60, kWindow = kMaxSourceLineShown - 6;  // room for two "..."
  const size_t size = d.source_line.size();
  const size_t caret =
      d.where.column > 0 ? std::min(static_cast<size_t>(d.where.column - 1), size) : 0;
  const size_t start = caret > kBefore ? std::min(caret - kBefore, size - kWindow) : 0;
  const size_t end = std::min(size, start + kWindow);
  std::string clipped = start > 0 ? "..." : "";
  clipped += d.source_line.substr(start, end - start);
  if (end < size) clipped += "...";
  d.caret_index = static_cast<int>(caret - start + (start > 0 ? 3 : 0));
  d.source_line = std::move(clipped);
}

}  // namespace

std::string FormatShortest(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string FormatNineDigits(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string Quoted(const std::string& name) { return "'" + name + "'"; }

std::string JoinNames(const std::vector<std::string>& names) {
  if (names.empty()) return "(none)";
  std::string out;
  for (const std::string& name : names) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

std::string FormatDiagnostic(const Diagnostic& diagnostic) {
  std::string out = diagnostic.where.file.empty() ? std::string("<input>") : diagnostic.where.file;
  if (diagnostic.where.line > 0) {
    out += ":" + std::to_string(diagnostic.where.line);
    if (diagnostic.where.column > 0) out += ":" + std::to_string(diagnostic.where.column);
  }
  out += ": ";
  out += SeverityName(diagnostic.severity);
  out += ": ";
  out += diagnostic.message;
  out += "\n";
  if (!diagnostic.source_line.empty()) {
    out += "    " + diagnostic.source_line + "\n";
    if (diagnostic.where.column > 0) {
      // Keep tabs so the caret lines up under the same character.
      std::string pad;
      const int n = std::min<int>(
          diagnostic.caret_index >= 0 ? diagnostic.caret_index : diagnostic.where.column - 1,
          static_cast<int>(diagnostic.source_line.size()));
      for (int i = 0; i < n; ++i) pad += diagnostic.source_line[i] == '\t' ? '\t' : ' ';
      out += "    " + pad + "^\n";
    }
  }
  return out;
}

void Diagnostics::Add(Diagnostic diagnostic) {
  ClipSourceLine(diagnostic);
  items_.push_back(std::move(diagnostic));
}

void Diagnostics::Error(SourceLocation where, std::string message, std::string source_line) {
  Add({Severity::kError, std::move(where), std::move(message), std::move(source_line)});
}

void Diagnostics::Warning(SourceLocation where, std::string message, std::string source_line) {
  Add({Severity::kWarning, std::move(where), std::move(message), std::move(source_line)});
}

void Diagnostics::Note(SourceLocation where, std::string message, std::string source_line) {
  Add({Severity::kNote, std::move(where), std::move(message), std::move(source_line)});
}

void Diagnostics::Append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

bool Diagnostics::has_errors() const { return error_count() > 0; }

int Diagnostics::error_count() const {
  return static_cast<int>(std::count_if(items_.begin(), items_.end(), [](const Diagnostic& d) {
    return d.severity == Severity::kError;
  }));
}

std::string Diagnostics::Format() const {
  std::string out;
  for (size_t i = 0; i < items_.size() && i < kMaxDiagnosticsShown; ++i)
    out += FormatDiagnostic(items_[i]);
  if (items_.size() > kMaxDiagnosticsShown)
    out += "... and " + std::to_string(items_.size() - kMaxDiagnosticsShown) +
           " more diagnostics (" + std::to_string(error_count()) + " errors in all)\n";
  return out;
}

std::pair<int, int> FirstInvalidUtf8(std::string_view text) {
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < text.size();) {
    const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (c < 0x80) {
      ++i;
      continue;
    }
    // Length and the allowed range of the second byte (RFC 3629: no overlongs, no
    // surrogates, nothing above U+10FFFF).
    size_t length = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
      length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    }
    bool ok = length > 0 && i + length <= text.size();
    for (size_t k = 1; ok && k < length; ++k) {
      const unsigned char b = byte(i + k);
      ok = k == 1 ? (b >= lo && b <= hi) : (b >= 0x80 && b <= 0xBF);
    }
    if (!ok) return {line, static_cast<int>(i - line_start) + 1};
    i += length;
  }
  return {0, 0};
}

std::string LineOfText(const std::string& text, int line) {
  if (line < 1) return {};
  size_t begin = 0;
  for (int i = 1; i < line; ++i) {
    begin = text.find('\n', begin);
    if (begin == std::string::npos) return {};
    ++begin;
  }
  size_t end = text.find('\n', begin);
  std::string out = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
  if (!out.empty() && out.back() == '\r') out.pop_back();
  return out;
}

}  // namespace ccert::model
