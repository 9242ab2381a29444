#pragma once

// The run log as an MCAP channel: one message per CSV row (the step record of every control
// period, `ddmr sim --csv` and `ddmr run --csv` alike), so that a recording holds what the
// CSV holds and `ddmr report` reads either. The columns are lib/runlog's CSV header, whatever
// it is: the schema (OMG IDL, a struct of one double per column, named as the header names
// it) is made from runlog::csv_header(), and a row's values are those write_csv_row prints,
// so a decoded message has the CSV's values exactly. A message is CDR (XCDR1, little-endian:
// the 4-byte encapsulation header, then the doubles).

#include <string>
#include <string_view>
#include <vector>

#include "ddmr/recording/mcap_file.hpp"
#include "ddmr/runlog/step_record.hpp"

namespace ddmr::recording {

class RunLogChannel {
 public:
  static constexpr std::string_view kSchemaName = "ddmr::runlog::Row";

  /// The topic `/<robot_id>/run_log`, its schema (from the CSV header) and encodings.
  [[nodiscard]] static ChannelSpec spec(std::string_view robot_id);
  /// The IDL of a struct with one double per column of `header` (comma-separated).
  [[nodiscard]] static std::string schema_text(std::string_view header);
  /// The column names of a schema that schema_text wrote; empty when `schema` is not one.
  [[nodiscard]] static std::vector<std::string> columns_of(std::string_view schema);

  /// The CDR message of one row into `out` (its buffer reused: no allocation once grown).
  void encode(const runlog::StepRecord& r, std::string& out);

 private:
  std::string row_;  ///< write_csv_row's text of the row
};

}  // namespace ddmr::recording
