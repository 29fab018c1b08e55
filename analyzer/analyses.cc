// The one list of analyses (analyzer/analysis.h). Adding an analysis: its file (or folder)
// under analyzer/, a value in AnalysisKind (analyzer/verdict.h), and one line here.
#include <memory>
#include <vector>

#include "analyzer/analysis.h"
#include "analyzer/asb.h"
#include "analyzer/coupled_compatibility.h"
#include "analyzer/joint_compatibility.h"
#include "analyzer/validity.h"

namespace ccert::analyzer {

const std::vector<std::unique_ptr<Analysis>>& AllAnalyses() {
  static const std::vector<std::unique_ptr<Analysis>>* const all = [] {
    auto* list = new std::vector<std::unique_ptr<Analysis>>;
    list->push_back(MakeJointCompatibilityAnalysis());
    list->push_back(MakeCoupledCompatibilityAnalysis());
    list->push_back(MakeValidityAnalysis());
    list->push_back(MakeAsbAnalysis());
    return list;
  }();
  return *all;
}

}  // namespace ccert::analyzer
