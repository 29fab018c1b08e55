// DIR/witness_<joint>.csv (witness_<pair>.csv for a coupled witness): the step-by-step trace
// of every witness in report.json, for plotting or replaying in another tool. Rendered from
// report.json, not from the analyzer's structures. Standard library only in this header.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ccert::reports {

/// One CSV file: its name inside the report directory and its text.
struct CsvTrace {
  std::string file_name;  // "witness_joint1.csv"
  std::string text;
  /// The analyses (indices into report.json's "analyses") whose witness this file holds:
  /// several when their traces are byte for byte the same (joints with the same limits and
  /// constraints), which then share the file named after the first of them.
  std::vector<size_t> analyses;
};

/// "witness_<joint>.csv" with every byte of `joint` outside [A-Za-z0-9._-] replaced by '_',
/// so that a joint name can never leave the report directory.
std::string WitnessCsvFileName(std::string_view joint);

/// One trace per distinct witness trace, in report order: analyses whose traces are identical
/// share one file (report.json keeps every witness); a name already taken (two joints that
/// sanitise alike) gets "_2", "_3", … before ".csv". A coupled witness's file is named
/// after its pair: "(body3, block)" gives "witness_body3_block.csv". The columns are those of
/// the witness, whatever they are: step, t_s, the keys of its initial_state, one u_<rest>
/// column per controls_<rest> array, then the other keys of its states. For a joint witness:
///   step,t_s,q_rad,qd_rad_per_s,qdd_rad_per_s2,u_rad_per_s,admissible_lower_rad_per_s,
///   admissible_upper_rad_per_s
/// A report stamped with its run (run_id) gives every trace a first line
///   # ccert VERSION, run RUN_ID, started UTC, case CASE_HASH
/// (a comment: pandas reads it with comment='#'); then
/// one row per witness state σ_0 … σ_N. u is the control applied from step k to k + 1
/// (empty on the last row); t_s = step × dt_s when the analysis has "joint": {"dt_s"}
/// (empty otherwise, e.g. for a coupled witness). Numbers are the shortest text that reads back to
/// the same double, so a trace replays exactly; non-finite values are "inf", "-inf", "nan". Throws
/// std::invalid_argument when `report_json` is not a ccert report.
std::vector<CsvTrace> RenderWitnessCsvs(std::string_view report_json);

}  // namespace ccert::reports
