// The run log channel: its schema is lib/runlog's CSV header as an OMG IDL struct of doubles,
// and a message is XCDR1 little-endian (the encapsulation header 00 01 00 00, then each
// column's double, 8-aligned from the header's end: the OMG CDR rules) holding the values
// the CSV row prints.

#include "ddmr/recording/run_log_channel.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <vector>

namespace ddmr::recording {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string f; std::getline(in, f, ',');) {
    out.push_back(f);
  }
  return out;
}

runlog::StepRecord sample_record() {
  runlog::StepRecord r;
  r.t_s = 12.34;
  r.reference.x_m = 1.0 / 3.0;
  r.reference.kappa_1_m = -2.5e-7;
  r.estimate.theta_rad = 3.14159;
  r.truth.y_m = -0.000123456789123;
  r.gains.kp = 12345.678;
  r.wheel_measured.right_rad_s = 6.0;
  return r;
}

TEST(RunLogChannel, TheSchemaHasOneDoublePerCsvColumnInOrder) {
  const ChannelSpec spec = RunLogChannel::spec("robot-01");
  EXPECT_EQ(spec.topic, "/robot-01/run_log");
  EXPECT_EQ(spec.schema_name, "ddmr::runlog::Row");
  EXPECT_EQ(spec.schema_encoding, "omgidl");
  EXPECT_EQ(spec.message_encoding, "cdr");
  EXPECT_NE(spec.schema_text.find("module ddmr {\nmodule runlog {\nstruct Row {\n  double t;\n"),
            std::string::npos);
  EXPECT_EQ(RunLogChannel::columns_of(spec.schema_text), split(std::string(runlog::csv_header())));
}

TEST(RunLogChannel, AColumnThatIsNoIdlNameIsRefused) {
  EXPECT_THROW((void)RunLogChannel::schema_text("t,x-y"), std::logic_error);
  EXPECT_THROW((void)RunLogChannel::schema_text("t,,x"), std::logic_error);
}

TEST(RunLogChannel, AMessageIsCdrOfTheCsvRowsValues) {
  const runlog::StepRecord r = sample_record();
  std::ostringstream csv;
  runlog::write_csv_row(csv, r);
  const std::vector<std::string> fields = split(csv.str());
  RunLogChannel channel;
  std::string msg;
  channel.encode(r, msg);
  ASSERT_EQ(msg.size(), 4 + 8 * fields.size());
  EXPECT_EQ(msg.substr(0, 4), std::string("\x00\x01\x00\x00", 4));  // CDR_LE
  for (std::size_t i = 0; i < fields.size(); ++i) {
    double v = 0.0;
    std::memcpy(&v, msg.data() + 4 + 8 * i, 8);
    EXPECT_EQ(v, std::stod(fields[i])) << "column " << i;
  }
  double t = 0.0;
  std::memcpy(&t, msg.data() + 4, 8);
  EXPECT_EQ(t, 12.34);
}

TEST(RunLogChannel, EncodingReusesItsBuffers) {
  RunLogChannel channel;
  std::string msg;
  channel.encode(sample_record(), msg);
  const std::string first = msg;
  channel.encode(sample_record(), msg);
  EXPECT_EQ(msg, first);
}

}  // namespace
}  // namespace ddmr::recording
