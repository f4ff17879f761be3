// The MCAP writer and reader without DDS: what is written reads back in order, byte
// for byte; a file cut short (a recorder killed) reads up to its last complete chunk;
// a damaged chunk is refused, naming where.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

#include "runtime/bag/mcap_reader.hpp"
#include "runtime/bag/mcap_writer.hpp"

namespace {

using namespace exg::bag;

struct Read {
  std::vector<uint16_t> channels;
  std::vector<uint32_t> sequences;
  std::vector<std::string> data;
};

Read read_all(McapReader& r) {
  Read out;
  r.read([&](const McapMessage& m) {
    out.channels.push_back(m.channel_id);
    out.sequences.push_back(m.sequence);
    out.data.emplace_back(m.data);
    return true;
  });
  return out;
}

std::string payload(uint32_t i) { return std::string(100 + i % 7, static_cast<char>('a' + i % 26)); }

class Mcap : public ::testing::TestWithParam<std::string> {
 protected:
  std::string path_ = (std::filesystem::temp_directory_path() /
                       ("exg_mcap_test_" + std::to_string(::getpid()) + ".mcap")).string();
  void TearDown() override { std::filesystem::remove(path_); }

  // 200 messages on two channels in chunks of about 1 KiB, the file closed.
  void write() { write_messages(true); }
  // The same in a child process that dies without closing the file, after its last
  // flush: what a recorder killed with SIGKILL leaves.
  void write_and_die() {
    const pid_t child = fork();
    if (child == 0) {
      try {
        write_messages(false);
      } catch (...) {
      }
      _exit(1);  // write_messages ends the child itself when it succeeds
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }

 private:
  void write_messages(bool close) {
    McapWriterOptions o;
    o.chunk_size = 1024;
    o.compression = GetParam();
    auto w = std::make_unique<McapWriter>(path_, o);
    const uint16_t s = w->add_schema("exg::msg::Chatter", "omgidl", "module exg { module msg { struct Chatter { string text; }; }; };");
    const uint16_t a = w->add_channel(s, "exg/a", "cdr", {{"reliability", "reliable"}});
    const uint16_t b = w->add_channel(s, "exg/b", "cdr");
    for (uint32_t i = 0; i < 200; ++i) w->write(i % 3 ? a : b, i, 1'000'000'000ull + i * 1000, i, payload(i));
    if (close) {
      w->close();
    } else {
      w->flush();
      _exit(0);  // the writer is never closed
    }
  }
};

TEST_P(Mcap, WhatIsWrittenReadsBackInOrder) {
  write();
  McapReader r(path_);
  const Read got = read_all(r);
  ASSERT_EQ(got.data.size(), 200u);
  for (uint32_t i = 0; i < 200; ++i) {
    EXPECT_EQ(got.sequences[i], i);
    EXPECT_EQ(got.data[i], payload(i));
    EXPECT_EQ(got.channels[i], i % 3 ? 1 : 2);
  }
  EXPECT_TRUE(r.complete());
  EXPECT_GT(r.chunks(), 10u);
  EXPECT_EQ(r.compressions().begin()->first, GetParam().empty() ? "none" : GetParam());
  ASSERT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.channels().at(1).topic, "exg/a");
  EXPECT_EQ(r.channels().at(1).metadata.at("reliability"), "reliable");
  EXPECT_EQ(r.schemas().at(1).encoding, "omgidl");
}

TEST_P(Mcap, AFileCutShortReadsUpToItsLastCompleteChunk) {
  write_and_die();
  const auto full = std::filesystem::file_size(path_);
  {
    McapReader r(path_);
    EXPECT_EQ(read_all(r).data.size(), 200u) << "every flushed chunk is in the file";
    EXPECT_FALSE(r.complete());
  }
  // Cut in the middle of the last chunk: the chunks before it still read.
  std::filesystem::resize_file(path_, full - 300);
  McapReader r(path_);
  const Read got = read_all(r);
  EXPECT_FALSE(r.complete());
  EXPECT_GT(got.data.size(), 100u);
  EXPECT_LT(got.data.size(), 200u);
  for (std::size_t i = 0; i < got.data.size(); ++i) EXPECT_EQ(got.data[i], payload(static_cast<uint32_t>(i)));
}

TEST_P(Mcap, ADamagedChunkIsRefusedWithItsOffset) {
  write();
  {
    std::fstream f(path_, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(400);  // inside the first chunk's records
    f.put('\x5a');
  }
  McapReader r(path_);
  try {
    read_all(r);
    FAIL() << "a damaged chunk was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("at byte "), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Compression, Mcap, ::testing::Values("zstd", ""),
                         [](const auto& p) { return p.param.empty() ? std::string("none") : p.param; });

TEST(McapReader, AFileThatIsNotMcapIsRefused) {
  const auto path = std::filesystem::temp_directory_path() / "exg_not_mcap.txt";
  std::ofstream(path) << "hello, not a recording\n";
  try {
    McapReader r(path.string());
    FAIL() << "opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is not an MCAP file"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
