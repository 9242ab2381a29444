// McapFile against foxglove/mcap's own reader (the vendored C++ one, third_party/mcap): what
// it writes reads back, chunked by log time, and a file cut where a killed process would
// leave it (after any completed chunk, or in the middle of one) reads up to its last
// complete chunk.

#include "ddmr/recording/mcap_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mcap/reader.hpp>
#include <string>
#include <vector>

namespace ddmr::recording {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (std::string("ddmr_mcap_") + std::to_string(::getpid()) + "_" + name))
      .string();
}

ChannelSpec test_channel() {
  return {"/r/test", "test::Msg", "jsonschema", R"({"type":"object"})", "json"};
}

struct ReadBack {
  std::vector<std::uint64_t> times;
  std::vector<std::string> payloads;
  bool footer = false;
};

ReadBack read_back(const std::string& path) {
  ReadBack r;
  mcap::McapReader reader;
  EXPECT_TRUE(reader.open(path).ok());
  r.footer =
      reader.readSummary(mcap::ReadSummaryMethod::NoFallbackScan, [](const mcap::Status&) {}).ok();
  mcap::ReadMessageOptions o;
  for (const auto& m : reader.readMessages([](const mcap::Status&) {}, o)) {
    r.times.push_back(m.message.logTime);
    r.payloads.emplace_back(reinterpret_cast<const char*>(m.message.data), m.message.dataSize);
  }
  return r;
}

/// 10 messages a second of log time for `seconds`, payload "m<i>".
void fill(McapFile& f, std::uint16_t ch, int seconds) {
  for (int i = 0; i < 10 * seconds; ++i) {
    f.write(ch, static_cast<std::uint64_t>(i) * 100'000'000u, static_cast<std::uint32_t>(i),
            std::string("{\"m\":") + std::to_string(i) + "}");
  }
}

TEST(McapFile, ReadsBackWithTheOfficialReader) {
  const std::string path = temp_path("read_back.mcap");
  {
    McapFile f(path, {});
    const std::uint16_t ch = f.add_channel(test_channel());
    fill(f, ch, 5);
    f.close();
    EXPECT_EQ(f.messages(), 50u);
    EXPECT_GE(f.chunks(), 5u);  // one per second of log time
  }
  const ReadBack r = read_back(path);
  EXPECT_TRUE(r.footer);
  ASSERT_EQ(r.payloads.size(), 50u);
  EXPECT_EQ(r.payloads[7], "{\"m\":7}");
  EXPECT_EQ(r.times[49], 4'900'000'000u);
  std::filesystem::remove(path);
}

TEST(McapFile, ACutFileReadsUpToItsLastCompleteChunk) {
  const std::string path = temp_path("cut.mcap");
  std::vector<std::uint64_t> chunk_ends;  // the file's size after each completed chunk
  {
    McapFile f(path, {});
    const std::uint16_t ch = f.add_channel(test_channel());
    for (int i = 0; i < 40; ++i) {
      const std::uint64_t chunks = f.chunks();
      f.write(ch, static_cast<std::uint64_t>(i) * 100'000'000u, i,
              std::string("{\"m\":") + std::to_string(i) + "}");
      if (f.chunks() != chunks) {
        chunk_ends.push_back(std::filesystem::file_size(path));  // on disk: flushed
      }
    }
    // Destroyed without close(): a kill would leave the file as it is now; the destructor's
    // footer is cut away below.
  }
  ASSERT_GE(chunk_ends.size(), 3u);
  std::ifstream in(path, std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), {});
  const std::string cut_path = temp_path("cut_copy.mcap");
  for (std::size_t k = 0; k < chunk_ends.size(); ++k) {
    // Cut right after chunk k's records, and in the middle of the next chunk.
    for (const std::uint64_t at : {chunk_ends[k], chunk_ends[k] + 17}) {
      std::ofstream(cut_path, std::ios::binary).write(whole.data(), static_cast<long>(at));
      const ReadBack r = read_back(cut_path);
      EXPECT_FALSE(r.footer);
      // Chunk k holds the messages of seconds 0..k: 10 (k + 1) of them, in order.
      ASSERT_EQ(r.payloads.size(), 10 * (k + 1)) << "cut at " << at;
      EXPECT_EQ(r.payloads.back(), std::string("{\"m\":") + std::to_string(10 * k + 9) + "}");
    }
  }
  std::filesystem::remove(cut_path);
  std::filesystem::remove(path);
}

TEST(McapFile, AnUnwritablePathIsOneClearError) {
  try {
    McapFile f("/nonexistent-dir/x.mcap", {});
    FAIL() << "opened";
  } catch (const RecordingError& e) {
    EXPECT_STREQ(e.what(), "cannot write /nonexistent-dir/x.mcap: No such file or directory");
  }
}

TEST(McapFile, AFullDiskIsAnError) {
  if (!std::filesystem::exists("/dev/full")) {
    GTEST_SKIP() << "no /dev/full";
  }
  EXPECT_THROW(
      {
        McapFile f("/dev/full", {});
        fill(f, f.add_channel(test_channel()), 3);
        f.close();
      },
      RecordingError);
}

}  // namespace
}  // namespace ddmr::recording
