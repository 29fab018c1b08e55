#include "constraints/internal/yaml_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <system_error>
#include <vector>

#include "model/spelling.h"

namespace ccert::constraints::internal {
namespace {

template <typename Items>
std::string Join(const Items& items) {
  return model::JoinNames(std::vector<std::string>(items.begin(), items.end()));
}

std::string ChildPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// The root mapping has the empty path; messages call it by the source's root name ("the
// case file").
std::string Display(const YamlSource& source, const std::string& path) {
  return path.empty() ? source.root_name() : path;
}

bool IsPlain(const YAML::Node& node) { return node.Tag() == "?"; }

bool IsYamlNonFinite(std::string_view s) {
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  return s == ".inf" || s == ".Inf" || s == ".INF" || s == ".nan" || s == ".NaN" || s == ".NAN" ||
         s == "inf" || s == "nan" || s == "infinity" || s == "Inf" || s == "NaN" || s == "Infinity";
}

}  // namespace

std::optional<YAML::Node> YamlSource::Parse() const {
  // YAML forbids C0 control characters other than tab, LF and CR (and DEL); yaml-cpp 0.7
  // can loop forever on some of them (found by tests/fuzz/case_file_fuzzer), so they are
  // rejected before parsing.
  int line = 1;
  int column = 1;
  for (const char c : text_) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20 && c != '\t' && c != '\n' && c != '\r') || byte == 0x7f) {
      static const char* kHex = "0123456789abcdef";
      model::SourceLocation where{file_, line, column};
      Error(where, std::string("control character 0x") + kHex[byte >> 4] + kHex[byte & 0xf] +
                       " is not allowed in a YAML file");
      return std::nullopt;
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  // One document: a `---` or `...` marker at the start of a line after some content starts
  // another. (YAML::LoadAll is not used: yaml-cpp 0.7 loops forever in it on a stray `,`.)
  bool content = false;
  int marker_line = 1;
  for (size_t begin = 0; begin < text_.size(); ++marker_line) {
    size_t end = text_.find('\n', begin);
    if (end == std::string::npos) end = text_.size();
    const std::string_view text_line(text_.data() + begin, end - begin);
    const bool marker = (text_line.substr(0, 3) == "---" || text_line.substr(0, 3) == "...") &&
                        (text_line.size() == 3 || text_line[3] == ' ' || text_line[3] == '\t' ||
                         text_line[3] == '\r');
    if (marker && content) {
      Error(model::SourceLocation{file_, marker_line, 1},
            "a case file holds one YAML document; remove this document marker and what follows");
      return std::nullopt;
    }
    const size_t first = text_line.find_first_not_of(" \t\r");
    if (!marker && first != std::string_view::npos && text_line[first] != '#') content = true;
    begin = end + 1;
  }
  // yaml-cpp reports syntax errors by throwing; this is the boundary where they become
  // diagnostics (nothing above it catches).
  try {
    return YAML::Load(text_);
  } catch (const YAML::Exception& e) {
    Error(e.mark, "YAML syntax error: " + e.msg);
    return std::nullopt;
  }
}

model::SourceLocation YamlSource::Where(const YAML::Mark& mark) const {
  model::SourceLocation where;
  where.file = file_;
  if (mark.line >= 0) {
    where.line = mark.line + 1;
    where.column = mark.column >= 0 ? mark.column + 1 : 0;
  }
  return where;
}

void YamlSource::Error(const YAML::Mark& mark, const std::string& message) const {
  Error(Where(mark), message);
}

void YamlSource::Error(const model::SourceLocation& where, const std::string& message) const {
  diagnostics_->Error(where, message, model::LineOfText(text_, where.line));
}

void YamlSource::Warning(const YAML::Mark& mark, const std::string& message) const {
  Warning(Where(mark), message);
}

void YamlSource::Warning(const model::SourceLocation& where, const std::string& message) const {
  diagnostics_->Warning(where, message, model::LineOfText(text_, where.line));
}

namespace {

void AppendNormalised(const YAML::Node& node, std::string* out) {
  const auto sized = [out](char kind, const std::string& text) {
    *out += kind + std::to_string(text.size()) + ":" + text;
  };
  switch (node.Type()) {
    case YAML::NodeType::Map:
      *out += "M" + std::to_string(node.size());
      for (const auto& entry : node) {
        AppendNormalised(entry.first, out);
        AppendNormalised(entry.second, out);
      }
      return;
    case YAML::NodeType::Sequence:
      *out += "S" + std::to_string(node.size());
      for (const YAML::Node& item : node) AppendNormalised(item, out);
      return;
    case YAML::NodeType::Scalar:
      if (node.Tag() == "?") {
        sized('P', node.Scalar());
      } else if (node.Tag() == "!") {
        sized('Q', node.Scalar());
      } else {
        sized('T', node.Tag());
        sized(':', node.Scalar());
      }
      return;
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      *out += "N";
      return;
  }
}

}  // namespace

std::string NormalisedText(const YAML::Node& root, std::initializer_list<std::string_view> skip) {
  if (!root.IsMap()) {
    std::string out;
    AppendNormalised(root, &out);
    return out;
  }
  std::string body;
  size_t kept = 0;
  for (const auto& entry : root) {
    const bool skipped = entry.first.IsScalar() &&
                         std::find(skip.begin(), skip.end(), entry.first.Scalar()) != skip.end();
    if (skipped) continue;
    ++kept;
    AppendNormalised(entry.first, &body);
    AppendNormalised(entry.second, &body);
  }
  return "M" + std::to_string(kept) + body;
}

std::string DescribeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a sequence";
  if (!IsPlain(node)) return "the string \"" + node.Scalar() + "\"";
  return "'" + node.Scalar() + "'";
}

namespace {

// Mark of a node, or `fallback` when the node is null (yaml-cpp marks a null value at the
// next token, possibly lines further down) or has no mark.
YAML::Mark MarkOr(const YAML::Node& node, const YAML::Mark& fallback) {
  if (!node.IsDefined() || node.IsNull()) return fallback;
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? fallback : mark;
}

}  // namespace

MapReader::MapReader(const YamlSource& source, const Value& value,
                     std::initializer_list<std::string_view> allowed_keys)
    : source_(source), self_(value) {
  if (!value.node.IsMap()) {
    source.Error(value.mark, Display(source, value.path) + " must be a mapping with keys " +
                                 Join(allowed_keys) + ", got " + DescribeNode(value.node));
    return;
  }
  ok_ = true;
  std::set<std::string> seen;
  for (auto it = value.node.begin(); it != value.node.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) {
      source.Error(MarkOr(key, value.mark),
                   Display(source, value.path) + ": keys must be names, got " + DescribeNode(key));
      continue;
    }
    const std::string name = key.Scalar();
    bool allowed = false;
    for (std::string_view k : allowed_keys) allowed = allowed || k == name;
    if (!allowed) {
      const std::string suggestion =
          model::DidYouMean(name, std::vector<std::string_view>(allowed_keys));
      source.Error(key.Mark(), "unknown key '" + name + "' in " + Display(source, value.path) +
                                   (suggestion.empty() ? "" : " (" + suggestion + ")") +
                                   "; expected one of: " + Join(allowed_keys));
      continue;
    }
    if (!seen.insert(name).second) {
      source.Error(key.Mark(), "duplicate key '" + name + "' in " + Display(source, value.path));
      continue;
    }
    entries_.push_back(
        {name, Value{it->second, ChildPath(value.path, name), MarkOr(it->second, key.Mark())}});
  }
}

bool MapReader::Has(std::string_view key) const { return Optional(key).has_value(); }

std::optional<Value> MapReader::Optional(std::string_view key) const {
  for (const auto& [name, value] : entries_)
    if (name == key) return value;
  return std::nullopt;
}

std::optional<Value> MapReader::Required(std::string_view key) const {
  std::optional<Value> value = Optional(key);
  if (!value && ok_) {
    source_.Error(self_.mark, Display(source_, self_.path) + ": missing required key '" +
                                  std::string(key) + "'");
  }
  return value;
}

std::vector<std::pair<std::string, Value>> ReadNamedEntries(const YamlSource& source,
                                                            const Value& value) {
  std::vector<std::pair<std::string, Value>> out;
  if (!value.node.IsMap()) {
    source.Error(value.mark,
                 value.path + " must be a mapping by name, got " + DescribeNode(value.node));
    return out;
  }
  std::set<std::string> seen;
  for (auto it = value.node.begin(); it != value.node.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar() || key.Scalar().empty()) {
      source.Error(MarkOr(key, value.mark),
                   value.path + ": keys must be names, got " + DescribeNode(key));
      continue;
    }
    const std::string name = key.Scalar();
    if (!seen.insert(name).second) {
      source.Error(key.Mark(), "duplicate key '" + name + "' in " + value.path);
      continue;
    }
    out.push_back(
        {name, Value{it->second, ChildPath(value.path, name), MarkOr(it->second, key.Mark())}});
  }
  return out;
}

std::optional<std::vector<Value>> ReadSequence(const YamlSource& source, const Value& value) {
  if (!value.node.IsSequence()) {
    source.Error(value.mark, value.path + " must be a sequence, got " + DescribeNode(value.node));
    return std::nullopt;
  }
  std::vector<Value> out;
  int index = 0;
  for (auto it = value.node.begin(); it != value.node.end(); ++it, ++index) {
    out.push_back(
        Value{*it, value.path + "[" + std::to_string(index) + "]", MarkOr(*it, value.mark)});
  }
  return out;
}

std::optional<double> ReadNumber(const YamlSource& source, const Value& value) {
  const YAML::Node& node = value.node;
  if (!node.IsScalar() || !IsPlain(node)) {
    source.Error(value.mark, value.path + " must be a number, got " + DescribeNode(node));
    return std::nullopt;
  }
  const std::string& text = node.Scalar();
  if (IsYamlNonFinite(text)) {
    source.Error(value.mark, value.path + " must be a finite number, got " + text);
    return std::nullopt;
  }
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double out = 0.0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, out);
  if (ec == std::errc::result_out_of_range) {
    source.Error(value.mark, value.path + " must be a finite number, got " + text +
                                 " (out of the range of a double)");
    return std::nullopt;
  }
  if (ec != std::errc() || ptr != end || digits.empty() || !std::isfinite(out)) {
    source.Error(value.mark, value.path + " must be a number, got " + DescribeNode(node));
    return std::nullopt;
  }
  return out;
}

bool ReadNumberTo(const YamlSource& source, const std::optional<Value>& value, double* out) {
  if (!value) return false;
  std::optional<double> number = ReadNumber(source, *value);
  if (!number) return false;
  *out = *number;
  return true;
}

std::optional<std::vector<double>> ReadNumbers(const YamlSource& source, const Value& value,
                                               int size, const std::string& size_reason) {
  std::optional<std::vector<Value>> items = ReadSequence(source, value);
  if (!items) return std::nullopt;
  if (size >= 0 && static_cast<int>(items->size()) != size) {
    source.Error(value.mark, value.path + " must have " + std::to_string(size) + " elements" +
                                 size_reason + ", got " + std::to_string(items->size()));
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (const Value& item : *items) {
    std::optional<double> number = ReadNumber(source, item);
    ok = ok && number.has_value();
    out.push_back(number.value_or(0.0));
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<bool> ReadBool(const YamlSource& source, const Value& value) {
  if (value.node.IsScalar() && IsPlain(value.node)) {
    const std::string& text = value.node.Scalar();
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  source.Error(value.mark, value.path + " must be true or false, got " + DescribeNode(value.node));
  return std::nullopt;
}

std::optional<std::string> ReadString(const YamlSource& source, const Value& value) {
  if (!value.node.IsScalar() || value.node.Scalar().empty()) {
    source.Error(value.mark,
                 value.path + " must be a non-empty string, got " + DescribeNode(value.node));
    return std::nullopt;
  }
  return value.node.Scalar();
}

std::optional<std::vector<std::string>> ReadStrings(const YamlSource& source, const Value& value) {
  std::optional<std::vector<Value>> items = ReadSequence(source, value);
  if (!items) return std::nullopt;
  std::vector<std::string> out;
  bool ok = true;
  for (const Value& item : *items) {
    std::optional<std::string> text = ReadString(source, item);
    ok = ok && text.has_value();
    if (text) out.push_back(*text);
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<std::string> ReadChoice(const YamlSource& source, const Value& value,
                                      std::initializer_list<std::string_view> choices) {
  return ReadChoice(source, value, std::vector<std::string_view>(choices));
}

std::optional<std::string> ReadChoice(const YamlSource& source, const Value& value,
                                      const std::vector<std::string_view>& choices) {
  if (value.node.IsScalar()) {
    for (std::string_view choice : choices)
      if (value.node.Scalar() == choice) return std::string(choice);
  }
  source.Error(value.mark, value.path + " must be one of " + Join(choices) + ", got " +
                               DescribeNode(value.node));
  return std::nullopt;
}

SourceText ReadSourceText(const YamlSource& source, const Value& value) {
  SourceText out;
  out.text = value.node.IsScalar() ? value.node.Scalar() : std::string();
  out.where = source.Where(value.mark);
  const std::string& text = source.text();
  const long pos = value.mark.pos;
  if (pos >= 0 && pos < static_cast<long>(text.size())) {
    const char first = text[static_cast<size_t>(pos)];
    if (first == '"' || first == '\'') {
      ++out.where.column;
    } else if (first == '|' || first == '>') {
      // A block scalar: its content starts on the next non-blank line, after the indent.
      size_t at = text.find('\n', static_cast<size_t>(pos));
      int line = out.where.line;
      while (at != std::string::npos) {
        ++line;
        const size_t begin = at + 1;
        const size_t content = text.find_first_not_of(" \t", begin);
        if (content == std::string::npos) break;
        if (text[content] != '\n' && text[content] != '\r') {
          out.where.line = line;
          out.where.column = static_cast<int>(content - begin) + 1;
          break;
        }
        at = content;
      }
    }
  }
  out.source_line = model::LineOfText(text, out.where.line);
  return out;
}

}  // namespace ccert::constraints::internal
