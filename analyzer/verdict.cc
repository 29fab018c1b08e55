#include "analyzer/verdict.h"

#include <algorithm>

namespace ccert::analyzer {
namespace {

struct VerdictEntry {
  Verdict verdict;
  const char* name;
  int exit_code;
};
constexpr VerdictEntry kVerdicts[] = {
    {Verdict::kCertified, "certified", kExitCertified},
    {Verdict::kCertifiedWithAsb, "certified_with_asb", kExitCertified},
    {Verdict::kIncompatible, "incompatible", kExitFinding},
    {Verdict::kAsbRequired, "asb_required", kExitFinding},
    {Verdict::kInvalid, "invalid", kExitFinding},
    {Verdict::kInconclusive, "inconclusive", kExitInconclusive},
};

const VerdictEntry& EntryOf(Verdict verdict) {
  for (const VerdictEntry& e : kVerdicts)
    if (e.verdict == verdict) return e;
  return kVerdicts[5];  // unreachable for a valid enum value
}

bool Any(const std::vector<AnalysisReport>& analyses, Verdict verdict) {
  return std::any_of(analyses.begin(), analyses.end(),
                     [verdict](const AnalysisReport& a) { return a.verdict == verdict; });
}

// What the analyses of a report are about, for the overall reason: "joint" when every
// analysis is a joint analysis, otherwise the general word.
// Validity analyses do not count: they are about every kind of row.
bool AllJoints(const std::vector<AnalysisReport>& analyses) {
  return std::all_of(analyses.begin(), analyses.end(), [](const AnalysisReport& a) {
    return a.kind == AnalysisKind::kJointCompatibility || a.kind == AnalysisKind::kValidity ||
           (a.kind == AnalysisKind::kAsb && a.verdict != Verdict::kCertifiedWithAsb);
  });
}

// An ASB analysis is left out: an ASB it could not verify changes nothing (the verdict is
// then what the compatibility analyses found); one it verified counts through asb_verified.
bool AnyOfKind(const std::vector<AnalysisReport>& analyses, Verdict verdict, bool validity) {
  return std::any_of(analyses.begin(), analyses.end(), [&](const AnalysisReport& a) {
    return a.kind != AnalysisKind::kAsb && a.verdict == verdict &&
           (a.kind == AnalysisKind::kValidity) == validity;
  });
}

}  // namespace

const char* VerdictName(Verdict verdict) { return EntryOf(verdict).name; }

int ExitCodeOf(Verdict verdict) { return EntryOf(verdict).exit_code; }

const std::vector<Verdict>& AllVerdicts() {
  static const std::vector<Verdict> all = [] {
    std::vector<Verdict> v;
    for (const VerdictEntry& e : kVerdicts) v.push_back(e.verdict);
    return v;
  }();
  return all;
}

const char* EvidenceName(Evidence evidence) {
  switch (evidence) {
    case Evidence::kProved:
      return "proved";
    case Evidence::kFalsified:
      return "falsified";
    case Evidence::kSampled:
      return "sampled";
  }
  return "sampled";
}

const char* AnalysisKindName(AnalysisKind kind) {
  switch (kind) {
    case AnalysisKind::kJointCompatibility:
      return "joint_compatibility";
    case AnalysisKind::kCoupledCompatibility:
      return "coupled_compatibility";
    case AnalysisKind::kValidity:
      return "validity";
    case AnalysisKind::kAsb:
      return "asb";
  }
  return "joint_compatibility";
}

const TraceColumn* WitnessReport::Column(const std::string& key) const {
  for (const std::vector<TraceColumn>* group : {&states, &annotations, &controls})
    for (const TraceColumn& c : *group)
      if (c.key == key) return &c;
  return nullptr;
}

const ConflictRow* WitnessReport::Conflict(const std::string& role) const {
  for (const ConflictRow& c : conflict)
    if (c.role == role) return &c;
  return nullptr;
}

Combined CombineVerdicts(const std::vector<AnalysisReport>& analyses, size_t not_analysed) {
  const bool joints = AllJoints(analyses);
  const bool asb_verified = Any(analyses, Verdict::kCertifiedWithAsb) && not_analysed == 0;
  if (Any(analyses, Verdict::kInvalid))
    return {Verdict::kInvalid,
            "a control constraint does not keep its e-state constraint between samples"};
  const bool validity_inconclusive = AnyOfKind(analyses, Verdict::kInconclusive, true);
  if (Any(analyses, Verdict::kIncompatible) || Any(analyses, Verdict::kAsbRequired)) {
    const std::string conflict = std::string(joints ? "a joint's constraints" : "the constraints") +
                                 " admit a reachable state with an empty admissible set";
    // The ASB covers the empty set, not a constraint that may not keep its limit between
    // samples: with an undecided validity the case is not certified, as without a conflict.
    if (asb_verified && !validity_inconclusive)
      return {Verdict::kCertifiedWithAsb, conflict + ", and the configured ASB is verified"};
    if (asb_verified)
      return {Verdict::kInconclusive,
              conflict +
                  "; the configured ASB is verified, but validity between samples (Def. "
                  "2) could be neither proved nor falsified for some e-state constraint"};
    const bool reformulable =
        std::any_of(analyses.begin(), analyses.end(), [](const AnalysisReport& a) {
          return (a.verdict == Verdict::kIncompatible || a.verdict == Verdict::kAsbRequired) &&
                 a.remedy == Remedy::kReformulation;
        });
    return {reformulable ? Verdict::kIncompatible : Verdict::kAsbRequired, conflict};
  }
  const bool compat_inconclusive = AnyOfKind(analyses, Verdict::kInconclusive, false);
  if (compat_inconclusive || validity_inconclusive || not_analysed > 0) {
    if (asb_verified && !validity_inconclusive)
      return {Verdict::kCertifiedWithAsb,
              "compatibility is not proved everywhere, but the configured ASB is verified"};
    if (compat_inconclusive)
      return {Verdict::kInconclusive, joints ? "compatibility of some joint could be neither "
                                               "proved nor falsified"
                                             : "some analysis could neither prove nor falsify "
                                               "its constraints"};
    if (not_analysed > 0)
      return {Verdict::kInconclusive,
              std::string(joints ? "every joint is proved" : "every analysis is proved") +
                  ", but " + std::to_string(not_analysed) +
                  (joints ? " coupled constraint rows were not analysed"
                          : " constraint rows were not analysed")};
    return {Verdict::kInconclusive,
            "compatibility is proved, but validity between samples (Def. 2) could be neither "
            "proved nor falsified for some e-state constraint"};
  }
  const bool validity = std::any_of(analyses.begin(), analyses.end(), [](const AnalysisReport& a) {
    return a.kind == AnalysisKind::kValidity;
  });
  const std::string kept =
      validity ? ", and every analysed e-state constraint is kept between samples (validity)" : "";
  if (joints)
    return {Verdict::kCertified, "every joint's constraint set is proved compatible" + kept};
  // A certified verdict names the analyses it rests on (DESIGN.md §5).
  std::vector<std::string> kinds;
  for (const AnalysisReport& a : analyses)
    if (a.kind != AnalysisKind::kValidity &&
        std::find(kinds.begin(), kinds.end(), AnalysisKindName(a.kind)) == kinds.end())
      kinds.push_back(AnalysisKindName(a.kind));
  std::string rests_on;
  for (size_t i = 0; i < kinds.size(); ++i)
    rests_on += (i == 0 ? "" : i + 1 == kinds.size() ? " and " : ", ") + kinds[i];
  return {Verdict::kCertified, "every constraint row is proved compatible, by " + rests_on +
                                   " (each analysis' warnings say what its proof assumes)" + kept};
}

}  // namespace ccert::analyzer
