#include "constraints/case_file.h"

#include <filesystem>

#include "constraints/internal/case_loader.h"
#include "constraints/internal/yaml_reader.h"
#include "model/diagnostics.h"
#include "model/text_file.h"

namespace ccert::constraints {

const char* ControlLevelName(ControlLevel level) {
  switch (level) {
    case ControlLevel::kVelocity:
      return "velocity";
  }
  return "velocity";
}

const char* ExecutionModelName(ExecutionModel model) {
  switch (model) {
    case ExecutionModel::kExact:
      return "exact";
    case ExecutionModel::kZohVelocity:
      return "zoh_velocity";
    case ExecutionModel::kLinearRamp:
      return "linear_ramp";
  }
  return "exact";
}

const char* AsbKindName(AsbKind kind) {
  switch (kind) {
    case AsbKind::kNone:
      return "none";
    case AsbKind::kMaxDeceleration:
      return "max_deceleration";
    case AsbKind::kMixable:
      return "mixable";
  }
  return "none";
}

bool InitialSet::IsPoint() const {
  return q_min == q_max && qd_min == qd_max && qdd_min == qdd_max;
}

std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t state) {
  for (const char c : bytes) {
    state ^= static_cast<std::uint64_t>(static_cast<unsigned char>(c));
    state *= 0x100000001b3ULL;
  }
  return state;
}

std::string FormatContentHash(std::uint64_t hash) {
  char buffer[17];
  static const char* kDigits = "0123456789abcdef";
  for (int i = 15; i >= 0; --i) {
    buffer[i] = kDigits[hash & 0xf];
    hash >>= 4;
  }
  buffer[16] = '\0';
  return buffer;
}

using internal::CaseLoader;
using internal::YamlSource;
namespace fs = std::filesystem;

model::LoadResult<Case> LoadCaseString(const std::string& text, const std::string& file_name,
                                       const CaseLoadOptions& options) {
  model::LoadResult<Case> result;
  if (const auto [line, column] = model::FirstInvalidUtf8(text); line > 0) {
    result.diagnostics.Error({file_name, line, column},
                             "the case file is not valid UTF-8 here; expected UTF-8 text");
    return result;
  }
  const YamlSource source(text, file_name, &result.diagnostics);
  std::optional<YAML::Node> root = source.Parse();
  if (root) {
    CaseLoader loader(source, fs::path(file_name).parent_path(),
                      model::PackageSearch::FromEnvironment(options.package_path));
    std::optional<Case> loaded = loader.Load(*root);
    if (loaded && !result.diagnostics.has_errors()) {
      loaded->file = file_name;
      result.value = std::move(loaded);
    }
  }
  internal::AddSourceLines(file_name, text, &result.diagnostics);
  return result;
}

model::LoadResult<Case> LoadCaseFile(const std::string& path, const CaseLoadOptions& options) {
  std::string why;
  std::optional<std::string> text = model::ReadTextFile(path, &why);
  if (!text) {
    model::LoadResult<Case> result;
    model::SourceLocation where;
    where.file = path;
    result.diagnostics.Error(where, "cannot read case file: " + why);
    return result;
  }
  return LoadCaseString(*text, path, options);
}

}  // namespace ccert::constraints
