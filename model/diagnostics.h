// Diagnostics for bad input: a source location and a message, printed like a compiler.
// The lowest folder owns them so every loader (URDF, mesh, case file) reports the same way.
// Depends on nothing but the standard library.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ccert::model {

/// A place in an input file. line and column are 1-based; 0 means "unknown".
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

enum class Severity { kError, kWarning, kNote };

/// One finding about an input file. `source_line` is the text of the offending line
/// (without newline) when known; it is printed under the message with a caret at `column`.
struct Diagnostic {
  Severity severity = Severity::kError;
  SourceLocation where;
  std::string message;
  std::string source_line;
  /// Where the caret goes in source_line (0-based), when it was clipped around the column;
  /// −1: at where.column.
  int caret_index = -1;
};

/// Source lines longer than this are kept as a window around the column ("..." marks the
/// cut), so that a huge one-line file cannot make every diagnostic copy it [bytes].
inline constexpr size_t kMaxSourceLineShown = 160;
/// Diagnostics::Format prints at most this many, then how many more there are.
inline constexpr size_t kMaxDiagnosticsShown = 50;

/// The shortest decimal text that reads back to the same double ("inf", "-inf", "nan" for
/// those): the one number format of messages, so that a value quoted in an error can be
/// pasted back into a case file exactly.
std::string FormatShortest(double value);

/// `%.9g`: the one fixed-precision number format of reports and summaries (nine significant
/// digits, deterministic across runs; "inf", "-inf", "nan" for those).
std::string FormatNineDigits(double value);

/// 'name' in single quotes: how messages quote a user's name.
std::string Quoted(const std::string& name);

/// "a, b, c" ("(none)" when empty): the one way messages and listings name several things.
std::string JoinNames(const std::vector<std::string>& names);

/// Formats one diagnostic as `FILE:LINE:COL: error: message`, followed by the source
/// line and a caret when they are known. Ends with a newline.
std::string FormatDiagnostic(const Diagnostic& diagnostic);

/// A collection of diagnostics; loaders append to it instead of throwing.
class Diagnostics {
 public:
  void Error(SourceLocation where, std::string message, std::string source_line = {});
  void Warning(SourceLocation where, std::string message, std::string source_line = {});
  void Note(SourceLocation where, std::string message, std::string source_line = {});
  void Add(Diagnostic diagnostic);
  void Append(const Diagnostics& other);

  bool has_errors() const;
  int error_count() const;
  bool empty() const { return items_.empty(); }
  const std::vector<Diagnostic>& items() const { return items_; }

  /// The diagnostics in the order added, formatted by FormatDiagnostic: the first
  /// kMaxDiagnosticsShown, then one line saying how many more there are.
  std::string Format() const;

 private:
  std::vector<Diagnostic> items_;
};

/// The result of loading something from a file: the value when there were no errors,
/// and every diagnostic found (warnings may accompany a value).
template <typename T>
struct LoadResult {
  std::optional<T> value;
  Diagnostics diagnostics;

  bool ok() const { return value.has_value() && !diagnostics.has_errors(); }
};

/// Where `text` first stops being valid UTF-8 (an invalid, overlong, surrogate or truncated
/// sequence), as a 1-based line and byte column; {0, 0} when all of it is valid. Reports and
/// JSON need valid UTF-8, so loaders refuse text that is not.
std::pair<int, int> FirstInvalidUtf8(std::string_view text);

/// Returns line `line` (1-based) of `text` without its newline, or "" when out of range.
std::string LineOfText(const std::string& text, int line);

}  // namespace ccert::model
