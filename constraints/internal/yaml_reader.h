// Reading a YAML document into typed values with compiler-style diagnostics: every value
// remembers where it was written, unknown and duplicate keys are errors, numbers must be
// finite. Private to constraints/ (the case-file loader); the only place yaml-cpp is seen.
// Nothing here throws on bad input.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "constraints/constraint_spec.h"
#include "model/diagnostics.h"

namespace ccert::constraints::internal {

// The text being read, its file name (for diagnostics), and where diagnostics go.
class YamlSource {
 public:
  YamlSource(std::string text, std::string file, model::Diagnostics* diagnostics)
      : text_(std::move(text)), file_(std::move(file)), diagnostics_(diagnostics) {}

  const std::string& text() const { return text_; }
  const std::string& file() const { return file_; }
  // What messages call the top level (its path is empty): "the case file" unless set.
  const std::string& root_name() const { return root_name_; }
  void set_root_name(std::string name) { root_name_ = std::move(name); }
  model::Diagnostics* diagnostics() const { return diagnostics_; }

  // Parses the whole text. On a syntax error, adds one diagnostic at the parser's position
  // and returns std::nullopt (yaml-cpp stops at the first syntax error).
  std::optional<YAML::Node> Parse() const;

  // 1-based location of a yaml-cpp mark (0-based); an invalid mark gives line 0.
  model::SourceLocation Where(const YAML::Mark& mark) const;
  void Error(const YAML::Mark& mark, const std::string& message) const;
  void Error(const model::SourceLocation& where, const std::string& message) const;
  void Warning(const YAML::Mark& mark, const std::string& message) const;
  void Warning(const model::SourceLocation& where, const std::string& message) const;

 private:
  std::string text_;
  std::string file_;
  model::Diagnostics* diagnostics_;
  std::string root_name_ = "the case file";
};

// A node with its dotted path in the document (`control.dt`, `initial.q[2]`) and the mark
// to cite for it (for an empty value, the mark of its key: yaml-cpp places null values at
// the next token).
struct Value {
  YAML::Node node;
  std::string path;
  YAML::Mark mark;

  bool IsNull() const { return !node.IsDefined() || node.IsNull(); }
};

// The normalised text of a document (the content hash's input): the data model only, so
// comments, indentation, line breaks, flow or block style and the quoting style of a string
// do not change it, while every key, value, order and whether a scalar was plain (a number,
// true, …) or quoted (a string) does. A mapping is "M<n>" and its n key–value pairs in
// document order, a sequence "S<n>" and its items, a null "N", a plain scalar "P<len>:text",
// a quoted one "Q<len>:text", a scalar with an explicit tag "T<len>:tag<len>:text". Top-level
// keys in `skip` are left out.
std::string NormalisedText(const YAML::Node& root, std::initializer_list<std::string_view> skip);

// What a node is, for messages: "a mapping", "a sequence", "nothing", "'text'".
std::string DescribeNode(const YAML::Node& node);

// The children of a mapping, checked once against the keys it may hold. Construction
// reports every unknown key (with the list of expected ones) and every duplicate key.
class MapReader {
 public:
  // When `value` is not a mapping, reports "PATH must be a mapping …" and reads as empty.
  MapReader(const YamlSource& source, const Value& value,
            std::initializer_list<std::string_view> allowed_keys);

  bool ok() const { return ok_; }  // false when the value was not a mapping
  bool Has(std::string_view key) const;
  // The value of `key`, or std::nullopt (no diagnostic).
  std::optional<Value> Optional(std::string_view key) const;
  // The value of `key`, or std::nullopt with "PATH: missing required key 'KEY'".
  std::optional<Value> Required(std::string_view key) const;
  // Every (key, value) in document order (for maps keyed by user names).
  const std::vector<std::pair<std::string, Value>>& entries() const { return entries_; }
  const Value& self() const { return self_; }

 private:
  const YamlSource& source_;
  Value self_;
  bool ok_ = false;
  std::vector<std::pair<std::string, Value>> entries_;
};

// Entries of a mapping whose keys are user names (joints, parameters): duplicates are
// reported, there is no list of allowed keys.
std::vector<std::pair<std::string, Value>> ReadNamedEntries(const YamlSource& source,
                                                            const Value& value);

// The elements of a sequence (reports "PATH must be a sequence …" otherwise).
std::optional<std::vector<Value>> ReadSequence(const YamlSource& source, const Value& value);

// A finite number written as a plain scalar (1.5, -2, 3e-3). Reports wrong types, quoted
// numbers, .inf/.nan and values out of the range of a double.
std::optional<double> ReadNumber(const YamlSource& source, const Value& value);
// As ReadNumber into *out for a value that may be absent (then false, no diagnostic).
bool ReadNumberTo(const YamlSource& source, const std::optional<Value>& value, double* out);
// A sequence of `size` numbers (any size when size < 0).
std::optional<std::vector<double>> ReadNumbers(const YamlSource& source, const Value& value,
                                               int size, const std::string& size_reason = {});
// true or false (also True, TRUE, False, FALSE: YAML 1.2's core schema), as a plain scalar.
std::optional<bool> ReadBool(const YamlSource& source, const Value& value);
// A non-empty scalar string.
std::optional<std::string> ReadString(const YamlSource& source, const Value& value);
// A sequence of non-empty strings.
std::optional<std::vector<std::string>> ReadStrings(const YamlSource& source, const Value& value);
// One of `choices`; otherwise "PATH must be one of a, b, c, got 'x'".
std::optional<std::string> ReadChoice(const YamlSource& source, const Value& value,
                                      std::initializer_list<std::string_view> choices);
std::optional<std::string> ReadChoice(const YamlSource& source, const Value& value,
                                      const std::vector<std::string_view>& choices);
// One of `values`, written as `name(value)` (the enum's one name function, e.g.
// ExecutionModelName); otherwise as ReadChoice.
template <typename E>
std::optional<E> ReadEnum(const YamlSource& source, const Value& value,
                          std::initializer_list<E> values, const char* (*name)(E)) {
  std::vector<std::string_view> choices;
  for (E v : values) choices.push_back(name(v));
  const std::optional<std::string> choice = ReadChoice(source, value, choices);
  if (!choice) return std::nullopt;
  for (E v : values)
    if (*choice == name(v)) return v;
  return std::nullopt;
}

// The text of a scalar with the location of its first character: inside the quotes for a
// quoted scalar, on the first content line for a block scalar (| or >).
SourceText ReadSourceText(const YamlSource& source, const Value& value);

}  // namespace ccert::constraints::internal
