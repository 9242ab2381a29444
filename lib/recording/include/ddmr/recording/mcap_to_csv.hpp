#pragma once

// `ddmr report RUN.mcap`: a recording's run log (RunLogChannel) back into the CSV that
// `ddmr sim --csv` writes, so that one report reads either. The columns are lib/runlog's CSV
// header of this build, each taken from the recorded field of its name; values are printed
// as the shortest text that reads back to the recorded double. A file whose footer is
// missing (a run killed, SIGKILL included) is read up to its last complete chunk, and said.

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace ddmr::recording {

struct CsvConversion {
  std::uint64_t rows = 0;
  /// Why the file was read only in part (no footer: the recording was cut; a damaged
  /// record), one line each; empty for a file closed cleanly.
  std::vector<std::string> warnings;
};

/// Whether `path` begins with MCAP's magic bytes (or is a beginning of them). False for a file
/// that cannot be read or is empty.
[[nodiscard]] bool is_mcap_file(const std::string& path);

/// Writes the CSV (header and rows) to `out`. Throws RecordingError naming the file and the
/// cause: not an MCAP file, no run log channel, a column of the CSV that the recording lacks,
/// a message of the wrong size, a chunk it cannot decompress.
CsvConversion mcap_to_csv(const std::string& path, std::ostream& out);

}  // namespace ddmr::recording
