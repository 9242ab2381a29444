#pragma once

#include <string>

namespace ddmr::app {

/// Runs tools/report.py (python3-matplotlib) on a run log: PNG figures and summary.md in
/// `out_dir`. Returns its exit code (127 when it cannot be started). Not real-time safe.
int run_report(const std::string& csv_path, const std::string& out_dir, const std::string& title);

/// The report script: $DDMR_REPORT_SCRIPT, else the one of this source tree or install.
[[nodiscard]] std::string report_script_path();

}  // namespace ddmr::app
