// The one way files are written (sim/files.h) and long work reports progress (sim/progress.h).
#include "sim/files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/error.h"
#include "sim/progress.h"

namespace fs = std::filesystem;

namespace tudp {
namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tudp_files_test_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FilesTest, WritesThroughATemporaryAndLeavesNothingElse) {
  const fs::path d = scratch("write");
  write_file_atomic(d / "a.json", "{\"x\": 1}\n");
  write_file_atomic(d / "a.json", "{\"x\": 2}\n");  // replaced whole
  EXPECT_EQ(slurp(d / "a.json"), "{\"x\": 2}\n");
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  EXPECT_EQ(n, 1);  // no .tmp left behind
}

TEST(FilesTest, AnUnwritablePlaceIsAnErrorNamingTheFileAndTheOldFileStays) {
  const fs::path d = scratch("missing");
  try {
    write_file_atomic(d / "no_such_dir" / "config.json", "x");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir/config.json"), std::string::npos) << e.what();
  }
  // a directory where the file should go: the rename fails, and what was there is kept
  fs::create_directories(d / "taken");
  std::ofstream(d / "taken" / "inside") << "kept";
  EXPECT_THROW(write_file_atomic(d / "taken", "x"), InputError);
  EXPECT_EQ(slurp(d / "taken" / "inside"), "kept");
  EXPECT_FALSE(fs::exists(d / "taken.tmp"));
}

TEST(FilesTest, ADirectoryThatCannotBeMadeNamesTheFlag) {
  const fs::path d = scratch("dirs");
  std::ofstream(d / "file") << "x";
  try {
    create_output_directory(d / "file" / "sub", "dataset directory (--out)");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cannot create dataset directory (--out)"), std::string::npos) << m;
    EXPECT_NE(m.find("file/sub"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(create_output_directory(d / "a" / "b", "x"));
  EXPECT_TRUE(fs::is_directory(d / "a" / "b"));
}

// what a Progress writes to a memory stream, with a clock the test moves
struct Captured {
  char* buf = nullptr;
  size_t size = 0;
  std::FILE* f = open_memstream(&buf, &size);
  double now = 0;
  ProgressOptions options(ProgressMode mode) {
    ProgressOptions o;
    o.mode = mode;
    o.out = f;
    o.clock = [this] { return now; };
    return o;
  }
  std::string text() {
    std::fflush(f);
    return std::string(buf, size);
  }
  ~Captured() {
    std::fclose(f);
    std::free(buf);
  }
};

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(ProgressTest, OffATerminalItWritesAPlainLineEveryFewSeconds) {
  Captured c;
  {
    Progress p("eval", "episodes", 80, 0, c.options(ProgressMode::kAuto));  // a memory stream is no terminal
    EXPECT_EQ(p.mode(), ProgressMode::kLines);
    EXPECT_TRUE(p.due());  // the first update is written at once
    for (int k = 1; k <= 80; ++k) {
      c.now = 0.125 * k;  // 10 s in all
      p.update(k);
    }
    EXPECT_FALSE(p.due());  // 4.875 s after the line at 5.125 s
  }
  const std::string t = c.text();
  EXPECT_EQ(t.find('\r'), std::string::npos) << t;
  // the first update, the first 5 s after it, and the last
  EXPECT_EQ(count(t, "\n"), 3u) << t;
  EXPECT_NE(t.find("eval 1/80 episodes"), std::string::npos) << t;
  EXPECT_NE(t.find("eval 41/80 episodes  8.0/s  ETA 5s\n"), std::string::npos) << t;
  EXPECT_NE(t.find("eval 80/80 episodes  8.0/s  in 10s\n"), std::string::npos) << t;
}

TEST(ProgressTest, OnATerminalItRedrawsOneBarAndEndsTheLine) {
  Captured c;
  {
    Progress p("train", "steps", 4, 2, c.options(ProgressMode::kBar));
    c.now = 60;
    p.update(3, "loss 0.5");
    c.now = 120;
    p.update(4, "loss 0.25");
  }
  const std::string t = c.text();
  EXPECT_EQ(count(t, "\r"), 3u) << t;
  EXPECT_EQ(count(t, "\n"), 1u) << t;
  // two steps were done before: the rate counts what this run did, one a minute
  EXPECT_NE(t.find("train [##################......] 3/4 steps  1.0/min  ETA 1m00s  loss 0.5"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("train [########################] 4/4 steps  1.0/min  in 2m00s  loss 0.25"),
            std::string::npos)
      << t;
}

TEST(ProgressTest, QuietWritesNothing) {
  Captured c;
  {
    Progress p("demos", "episodes", 3, 0, c.options(ProgressMode::kQuiet));
    EXPECT_FALSE(p.due());
    p.update(1);
    p.finish();
  }
  EXPECT_EQ(c.text(), "");
}

TEST(ProgressTest, DurationsReadAsPeopleSayThem) {
  EXPECT_EQ(human_duration(42.4), "42s");
  EXPECT_EQ(human_duration(185), "3m05s");
  EXPECT_EQ(human_duration(7620), "2h07m");
  EXPECT_EQ(human_duration(-1), "?");
}

}  // namespace
}  // namespace tudp
