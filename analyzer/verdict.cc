#include "analyzer/verdict.h"

namespace ccert::analyzer {

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kCertified:
      return "certified";
    case Verdict::kCertifiedWithAsb:
      return "certified_with_asb";
    case Verdict::kIncompatible:
      return "incompatible";
    case Verdict::kAsbRequired:
      return "asb_required";
    case Verdict::kInvalid:
      return "invalid";
    case Verdict::kInconclusive:
      return "inconclusive";
  }
  return "inconclusive";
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

int ExitCodeOf(Verdict verdict) {
  switch (verdict) {
    case Verdict::kCertified:
    case Verdict::kCertifiedWithAsb:
      return kExitCertified;
    case Verdict::kIncompatible:
    case Verdict::kAsbRequired:
    case Verdict::kInvalid:
      return kExitFinding;
    case Verdict::kInconclusive:
      return kExitInconclusive;
  }
  return kExitInconclusive;
}

}  // namespace ccert::analyzer
