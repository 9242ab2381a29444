// A recording's run log back to the CSV: the same header as lib/runlog's, and rows whose
// values are the CSV's (ddmr sim --csv) exactly; a recording cut short reads to its last
// complete chunk and says so; a file that is not a recording is one clear error.

#include "ddmr/recording/mcap_to_csv.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ddmr/recording/mcap_recorder.hpp"

namespace ddmr::recording {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (std::string("ddmr_csv_") + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::vector<runlog::StepRecord> records(int n) {
  std::vector<runlog::StepRecord> out;
  for (int i = 0; i < n; ++i) {
    runlog::StepRecord r;
    r.t_s = 0.01 * i;
    r.reference.x_m = 0.1 * i + 1.0 / 7.0;
    r.estimate.theta_rad = -0.001 * i;
    r.gains.kd = 1e-5 * i;
    r.wheel_command.left_rad_s = 3.3 * i;
    out.push_back(r);
  }
  return out;
}

std::vector<std::vector<double>> parse_csv(const std::string& text, std::string& header) {
  std::istringstream in(text);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) {
      row.push_back(std::stod(f));
    }
    rows.push_back(row);
  }
  return rows;
}

TEST(McapToCsv, GivesTheCsvOfTheRecordedRows) {
  const std::string path = temp_path("rows.mcap");
  const auto recs = records(350);
  std::ostringstream csv;
  csv << runlog::csv_header() << '\n';
  {
    McapRecorder rec(path, {});
    for (const auto& r : recs) {
      rec.record_step(r);
      runlog::write_csv_row(csv, r);
      csv << '\n';
    }
    rec.close();
  }
  ASSERT_TRUE(is_mcap_file(path));
  std::ostringstream out;
  const CsvConversion c = mcap_to_csv(path, out);
  EXPECT_EQ(c.rows, recs.size());
  EXPECT_TRUE(c.warnings.empty());
  std::string h1;
  std::string h2;
  const auto want = parse_csv(csv.str(), h1);
  const auto got = parse_csv(out.str(), h2);
  EXPECT_EQ(h2, runlog::csv_header());
  EXPECT_EQ(got, want);
  std::filesystem::remove(path);
}

TEST(McapToCsv, ACutRecordingReadsToItsLastChunkAndSaysSo) {
  const std::string path = temp_path("cut.mcap");
  std::uint64_t size_after_chunks = 0;
  {
    McapRecorder rec(path, {});
    for (const auto& r : records(350)) {  // 3.5 s: three chunks complete
      rec.record_step(r);
    }
    size_after_chunks = rec.file().bytes();
    std::filesystem::resize_file(path, size_after_chunks);  // what a kill leaves on disk
    std::ostringstream out;
    const CsvConversion c = mcap_to_csv(path, out);
    EXPECT_EQ(c.rows, 300u);
    ASSERT_FALSE(c.warnings.empty());
    EXPECT_NE(c.warnings[0].find("no footer"), std::string::npos) << c.warnings[0];
  }
  std::filesystem::remove(path);
}

TEST(McapToCsv, NotARecordingIsAClearError) {
  const std::string path = temp_path("not.mcap");
  std::ofstream(path) << "t,x\n1,2\n";
  EXPECT_FALSE(is_mcap_file(path));
  std::ostringstream out;
  try {
    (void)mcap_to_csv(path, out);
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("not a readable MCAP file"), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(McapToCsv, AFileCutInsideTheMagicIsAnMcapTooSmallToRead) {
  // MCAP's magic: 0x89 "MCAP" "0" "\r\n" (the MCAP specification).
  const std::string path = temp_path("magic.mcap");
  std::ofstream(path, std::ios::binary) << "\x89MCA";
  EXPECT_TRUE(is_mcap_file(path));
  std::ostringstream out;
  EXPECT_THROW((void)mcap_to_csv(path, out), RecordingError);
  std::ofstream(path, std::ios::binary) << "";
  EXPECT_FALSE(is_mcap_file(path));
  std::filesystem::remove(path);
}

TEST(McapToCsv, ARecordingWithoutARunLogIsAClearError) {
  const std::string path = temp_path("no_log.mcap");
  {
    McapFile f(path, {});
    const auto ch = f.add_channel({"/x", "x", "jsonschema", "{}", "json"});
    f.write(ch, 1, 0, "{}");
    f.close();
  }
  std::ostringstream out;
  try {
    (void)mcap_to_csv(path, out);
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("no run log"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ddmr::recording
