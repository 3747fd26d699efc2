// The shared text helpers: splitting, whole-token numbers, line numbers, file:line
// messages and write-then-rename.
#include "terrain/text_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace bt::text {
namespace {

TEST(TextIo, TrimAndSplit) {
  EXPECT_EQ(trim(" \t a b \r\n"), "a b");
  EXPECT_EQ(trim(" \t\r\n"), "");
  EXPECT_EQ(split_ws("  v 1\t2  3\r"), (std::vector<std::string>{"v", "1", "2", "3"}));
  EXPECT_TRUE(split_ws(" \t ").empty());
  EXPECT_EQ(split_csv(" 1, 2 ,3"), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(split_csv("1,,3,"), (std::vector<std::string>{"1", "", "3", ""}));
  EXPECT_EQ(split_csv(""), (std::vector<std::string>{""}));
  EXPECT_EQ(lower("NCols"), "ncols");
}

TEST(TextIo, NumbersAreWholeTokens) {
  double v = 0.0;
  EXPECT_TRUE(parse_double("+1.5e3", v));
  EXPECT_EQ(v, 1500.0);
  EXPECT_TRUE(parse_double("-0.25", v));
  EXPECT_EQ(v, -0.25);
  EXPECT_TRUE(parse_double("nan", v));
  EXPECT_TRUE(std::isnan(v));
  for (const char* bad : {"", "+", "-", "+-1", "++1", "1.5x", " 1", "1 ", "0x10", "1e400"}) {
    EXPECT_FALSE(parse_double(bad, v)) << "'" << bad << "'";
  }
  long n = 0;
  EXPECT_TRUE(parse_long("+42", n));
  EXPECT_EQ(n, 42);
  EXPECT_TRUE(parse_long("-7", n));
  EXPECT_EQ(n, -7);
  for (const char* bad : {"", "+", "-", "+-1", "1.0", "3/4", "99999999999999999999"}) {
    EXPECT_FALSE(parse_long(bad, n)) << "'" << bad << "'";
  }
}

TEST(TextIo, LinesAreNumberedFromOneAndKeepTheirCr) {
  LineCursor c("a\r\n\nb");
  std::string_view line;
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "a\r");
  EXPECT_EQ(c.number(), 1);
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "b");
  EXPECT_EQ(c.number(), 3);
  EXPECT_FALSE(c.next(line));
  LineCursor trailing("x\n");
  ASSERT_TRUE(trailing.next(line));
  EXPECT_FALSE(trailing.next(line)) << "a final newline ends the last line, no empty line after";
}

TEST(TextIo, ErrorsNameFileAndLine) {
  EXPECT_EQ(where("a.asc", 3), "a.asc:3");
  EXPECT_EQ(where("a.asc", 0), "a.asc");
  try {
    fail_at<std::invalid_argument>("m.obj", 7, "bad face");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "m.obj:7: bad face");
  }
}

TEST(TextIo, WritesThenRenamesAndLeavesNothingOnFailure) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "bt_text_io";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  write_file_atomically(path, "hello\n");
  EXPECT_EQ(read_file(path), "hello\n");
  EXPECT_FALSE(fs::exists(path + ".partial"));
  write_file_atomically(path, "again");
  EXPECT_EQ(read_file(path), "again");
  const std::string missing = (dir / "no_such_dir" / "x.txt").string();
  EXPECT_THROW(write_file_atomically(missing, "x"), std::runtime_error);
  EXPECT_FALSE(fs::exists(missing + ".partial"));
  try {
    read_file((dir / "absent.asc").string(), "heightfield file");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.asc: cannot open heightfield file"),
              std::string::npos);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace bt::text
