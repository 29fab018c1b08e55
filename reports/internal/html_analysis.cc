#include "reports/internal/html_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "reports/internal/escape.h"

namespace ccert::reports::internal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::optional<double> Limit(const Json& limits, std::string_view key) {
  const std::optional<double> v = Number(limits, key);
  return v && std::isfinite(*v) ? v : std::nullopt;
}

JointLimits ReadLimits(const Json& l) {
  JointLimits out;
  out.q_min = Limit(l, "q_min_rad");
  out.q_max = Limit(l, "q_max_rad");
  out.qd_min = Limit(l, "qd_min_rad_per_s");
  out.qd_max = Limit(l, "qd_max_rad_per_s");
  out.qdd_min = Limit(l, "qdd_min_rad_per_s2");
  out.qdd_max = Limit(l, "qdd_max_rad_per_s2");
  out.qddd_min = Limit(l, "qddd_min_rad_per_s3");
  out.qddd_max = Limit(l, "qddd_max_rad_per_s3");
  return out;
}

std::optional<WitnessData> ReadSeries(const Json& witness) {
  const Json& states = Array(witness, "states");
  if (states.empty()) return std::nullopt;
  WitnessData w;
  for (const Json& s : states) {
    w.q.push_back(Number(s, "q_rad").value_or(kNaN));
    w.qd.push_back(Number(s, "qd_rad_per_s").value_or(kNaN));
    w.qdd.push_back(Number(s, "qdd_rad_per_s2").value_or(kNaN));
    w.lower.push_back(Number(s, "admissible_lower_rad_per_s").value_or(kNaN));
    w.upper.push_back(Number(s, "admissible_upper_rad_per_s").value_or(kNaN));
  }
  w.u = NumbersOrNaN(witness, "controls_rad_per_s");
  return w;
}

CoupledWitnessData ReadCoupled(const Json& witness) {
  CoupledWitnessData w;
  w.pair = String(witness, "pair");
  w.joints = CoupledJoints(witness);
  const Json& states = Array(witness, "states");
  const auto column = [&](const std::string& key) {
    std::vector<double> out;
    for (const Json& s : states) out.push_back(Number(s, key).value_or(kNaN));
    return out;
  };
  for (const std::string& j : w.joints) {
    w.q.push_back(column(JointPositionKey(j)));
    w.qd.push_back(column(JointVelocityKey(j)));
    w.qdd.push_back(column(JointAccelerationKey(j)));
    w.u.push_back(NumbersOrNaN(witness, JointControlsKey(j)));
  }
  w.distance = column("distance_m");
  w.approach = column("approach_speed_m_per_s");
  w.allowed = column("allowed_approach_speed_m_per_s");
  w.absorbable = column("absorbable_speed_m_per_s");
  w.margin = column("margin_rad_per_s");
  return w;
}

// A curve with at least one point; its two arrays cut to the shorter.
std::optional<PhaseCurveData> ReadCurve(const Json& plane, std::string_view key) {
  const Json* c = Find(plane, key);
  if (c == nullptr || !c->is_object()) return std::nullopt;
  PhaseCurveData out{NumbersOrNaN(*c, "q_rad"), NumbersOrNaN(*c, "qd_rad_per_s")};
  const size_t n = std::min(out.q.size(), out.qd.size());
  if (n == 0) return std::nullopt;
  out.q.resize(n);
  out.qd.resize(n);
  return out;
}

std::optional<PhasePlaneData> ReadPhasePlane(const Json& analysis) {
  const Json* pp = Find(analysis, "phase_plane");
  const Json* q = Find(pp, "q_rad");
  if (q == nullptr || !q->is_array()) return std::nullopt;
  PhasePlaneData out;
  out.q = NumbersOrNaN(*pp, "q_rad");
  out.lower = NumbersOrNaN(*pp, "qd_lower_rad_per_s");
  out.upper = NumbersOrNaN(*pp, "qd_upper_rad_per_s");
  out.lower.resize(out.q.size(), kNaN);
  out.upper.resize(out.q.size(), kNaN);
  out.qdd = Number(*pp, "qdd_rad_per_s2");
  out.evidence = Text(*pp, "evidence");
  out.ivs_towards_max = ReadCurve(*pp, "ivs_towards_max");
  out.ivs_towards_min = ReadCurve(*pp, "ivs_towards_min");
  const std::optional<double> entry = Number(*pp, "witness_ivs_entry_step");
  if (entry && *entry >= 0 && *entry == std::floor(*entry))
    out.witness_ivs_entry = static_cast<size_t>(*entry);
  return out;
}

}  // namespace

AnalysisView ReadAnalysis(const Json& a, size_t index) {
  AnalysisView out;
  out.index = index;
  out.node = &a;
  out.name = Text(a, "name").value_or("analysis " + std::to_string(index + 1));
  out.verdict = Text(a, "verdict").value_or("");
  out.evidence = Text(a, "evidence").value_or("");
  out.kind = Text(a, "kind");
  if (const Json* joint = FindObject(a, "joint")) {
    out.joint_name = Text(*joint, "name");
    out.dt = Number(*joint, "dt_s");
    if (const Json* l = FindObject(*joint, "limits")) out.limits = ReadLimits(*l);
  }
  if (const Json* w = FindObject(a, "witness")) {
    out.witness = w;
    if (IsCoupled(a)) {
      out.coupled = ReadCoupled(*w);
    } else {
      out.series = ReadSeries(*w);
    }
    if (!out.joint_name) out.joint_name = Text(*w, "joint");
  }
  out.phase_plane = ReadPhasePlane(a);
  return out;
}

const char* Tone(std::string_view verdict) {
  static constexpr std::pair<VerdictGroup, const char*> kTones[] = {
      {VerdictGroup::kCertified, "good"},
      {VerdictGroup::kFinding, "bad"},
      {VerdictGroup::kInconclusive, "warn"},
  };
  const VerdictGroup group = GroupOf(verdict);
  for (const auto& [g, tone] : kTones)
    if (g == group) return tone;
  return "unknown";
}

bool IsFinding(const AnalysisView& a) { return GroupOf(a.verdict) != VerdictGroup::kCertified; }

std::string Html(std::string_view text) { return Escape(text, Escaping::kHtml); }

std::string Html(const std::optional<std::string>& text, std::string_view fallback) {
  return Html(text ? std::string_view(*text) : fallback);
}

std::string Code(std::string_view text) { return "<code>" + Html(text) + "</code>"; }

std::string Missing(std::string_view what) { return "<p class=\"missing\">" + Html(what) + "</p>"; }

std::string Badge(std::string_view verdict) {
  return "<span class=\"badge tone-" + std::string(Tone(verdict)) + "\">" +
         (verdict.empty() ? std::string("(no verdict)") : Html(verdict)) + "</span>";
}

std::string HtmlList(std::string_view tag, std::string_view css_class,
                     const std::vector<std::string>& items) {
  std::string s = "<" + std::string(tag) + " class=\"" + std::string(css_class) + "\">";
  for (const std::string& item : items) s += "<li>" + Html(item) + "</li>";
  return s + "</" + std::string(tag) + ">";
}

}  // namespace ccert::reports::internal
