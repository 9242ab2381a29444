#include "ddmr/recording/mcap_to_csv.hpp"

#include <charconv>
#include <cstring>
#include <fstream>
#include <mcap/reader.hpp>
#include <optional>

#include "ddmr/recording/mcap_file.hpp"
#include "ddmr/recording/run_log_channel.hpp"
#include "ddmr/runlog/step_record.hpp"

namespace ddmr::recording {
namespace {

constexpr std::size_t kCdrHeaderBytes = 4;

std::vector<std::string> split_header(std::string_view header) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= header.size()) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    names.emplace_back(header.substr(start, comma - start));
    start = comma + 1;
  }
  return names;
}

/// For each column of this build's CSV, its index among the recorded fields.
std::vector<std::size_t> column_map(const std::string& path, const std::vector<std::string>& rec) {
  std::vector<std::size_t> map;
  for (const std::string& name : split_header(runlog::csv_header())) {
    std::size_t i = 0;
    while (i < rec.size() && rec[i] != name) {
      ++i;
    }
    if (i == rec.size()) {
      throw RecordingError(path + ": the run log has no column '" + name +
                           "' (recorded by another version of ddmr)");
    }
    map.push_back(i);
  }
  return map;
}

struct RowWriter {
  const std::string& path;
  std::ostream& out;
  std::optional<std::uint16_t> channel;
  std::vector<std::string> recorded;
  std::vector<std::size_t> map;

  /// Writes the message's row when it is one of the run log's.
  bool take(const mcap::MessageView& m) {
    if (m.schema == nullptr || m.schema->name != RunLogChannel::kSchemaName) {
      return false;  // the Foxglove channels
    }
    if (!channel) {
      channel = m.channel->id;
      const std::string_view text(reinterpret_cast<const char*>(m.schema->data.data()),
                                  m.schema->data.size());
      recorded = RunLogChannel::columns_of(text);
      map = column_map(path, recorded);
    } else if (*channel != m.channel->id) {
      throw RecordingError(path + ": more than one run log (" + m.channel->topic + ")");
    }
    const std::size_t want = kCdrHeaderBytes + 8 * recorded.size();
    if (m.message.dataSize != want) {
      throw RecordingError(path + std::string(": a run log message of ") +
                           std::to_string(m.message.dataSize) + std::string(" bytes, not ") +
                           std::to_string(want));
    }
    char text[32];
    for (std::size_t c = 0; c < map.size(); ++c) {
      double v = 0.0;
      std::memcpy(&v, m.message.data + kCdrHeaderBytes + 8 * map[c], sizeof v);
      const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
      if (c > 0) {
        out << ',';
      }
      out.write(text, end - text);
    }
    out << '\n';
    return true;
  }
};

}  // namespace

bool is_mcap_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof mcap::Magic] = {};
  in.read(magic, sizeof magic);
  // A file cut inside the magic is one too (the reader then says it is too small).
  const auto n = static_cast<std::size_t>(in.gcount());
  return n > 0 && std::memcmp(magic, mcap::Magic, n) == 0;
}

CsvConversion mcap_to_csv(const std::string& path, std::ostream& out) {
  mcap::McapReader reader;
  if (const mcap::Status s = reader.open(path); !s.ok()) {
    throw RecordingError(path + ": not a readable MCAP file: " + s.message);
  }
  CsvConversion result;
  const mcap::Status summary =
      reader.readSummary(mcap::ReadSummaryMethod::NoFallbackScan, [](const mcap::Status&) {});
  if (!summary.ok()) {
    result.warnings.push_back(path + ": no footer (the recording was cut: its run killed?); " +
                              "read up to its last complete chunk");
  }
  out << runlog::csv_header() << '\n';
  RowWriter rows{path, out, std::nullopt, {}, {}};
  const auto on_problem = [&](const mcap::Status& s) {
    // Past the last complete chunk of a cut file: its partial record ends the reading.
    if (result.warnings.size() < 4) {
      result.warnings.push_back(path + ": " + s.message);
    }
  };
  mcap::ReadMessageOptions options;
  options.readOrder = mcap::ReadMessageOptions::ReadOrder::FileOrder;
  for (const mcap::MessageView& m : reader.readMessages(on_problem, options)) {
    result.rows += rows.take(m) ? 1 : 0;
  }
  if (!rows.channel) {
    throw RecordingError(path + ": no run log in this MCAP file (channel '/ROBOT/run_log', " +
                         std::string("schema ") + std::string(RunLogChannel::kSchemaName) + ")" +
                         (result.warnings.empty() ? "" : "; " + result.warnings.back()));
  }
  return result;
}

}  // namespace ddmr::recording
