#include "ddmr/recording/run_log_channel.hpp"

#include <bit>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace ddmr::recording {
namespace {

// CDR_LE: the doubles are copied as they are in memory.
static_assert(std::endian::native == std::endian::little);

constexpr std::string_view kFieldPrefix = "  double ";

bool is_identifier(std::string_view s) {
  if (s.empty() || (std::isalpha(static_cast<unsigned char>(s[0])) == 0 && s[0] != '_')) {
    return false;
  }
  for (const char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') {
      return false;
    }
  }
  return true;
}

}  // namespace

std::string RunLogChannel::schema_text(std::string_view header) {
  std::string idl =
      "// ddmr's run log (lib/runlog): one message per row of `ddmr sim --csv` / `ddmr run\n"
      "// --csv`, one double per column, in the CSV's order and with its names and values.\n"
      "module ddmr {\nmodule runlog {\nstruct Row {\n";
  std::size_t start = 0;
  while (start <= header.size()) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    const std::string_view name = header.substr(start, comma - start);
    if (!is_identifier(name)) {
      // A column an IDL field cannot be named after: lib/runlog's header changed.
      throw std::logic_error(std::string("run log column '") + std::string(name) +
                             "' is not an IDL name");
    }
    idl.append(kFieldPrefix).append(name).append(";\n");
    start = comma + 1;
  }
  idl += "};\n};\n};\n";
  return idl;
}

std::vector<std::string> RunLogChannel::columns_of(std::string_view schema) {
  std::vector<std::string> columns;
  std::istringstream in{std::string(schema)};
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(kFieldPrefix, 0) == 0 && line.size() > kFieldPrefix.size() + 1 &&
        line.back() == ';') {
      columns.push_back(line.substr(kFieldPrefix.size(), line.size() - kFieldPrefix.size() - 1));
    }
  }
  return columns;
}

ChannelSpec RunLogChannel::spec(std::string_view robot_id) {
  std::string topic("/");
  topic.append(robot_id).append("/run_log");
  return ChannelSpec{topic, std::string(kSchemaName), "omgidl", schema_text(runlog::csv_header()),
                     "cdr"};
}

void RunLogChannel::encode(const runlog::StepRecord& r, std::string& out) {
  // The values as the CSV prints them, parsed back: the message and the CSV row agree to
  // the bit, and a column added to lib/runlog is recorded with no change here.
  std::ostringstream text;
  runlog::write_csv_row(text, r);
  row_ = text.str();
  out.assign("\x00\x01\x00\x00", 4);  // CDR_LE, XCDR1
  const char* p = row_.c_str();
  for (;;) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    out.append(bytes, sizeof bytes);
    if (*end != ',') {
      break;
    }
    p = end + 1;
  }
}

}  // namespace ddmr::recording
