#include "core/csv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

std::string message_of(const std::string& text) {
  try {
    const auto t = CsvTable::parse(text, "t.csv");
    for (const auto& column : t.header()) t.numeric_column(column);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CsvTable, ReadsNumericColumnsWithCommentsQuotesAndCrlf) {
  const auto t = CsvTable::parse("# a comment\r\ntime_s,speed_kmh,\"name\"\r\n0,0,\"a, b\"\r\n1,+2.5,c\r\n", "t.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.numeric_column("speed_kmh"), (std::vector<double>{0.0, 2.5}));
  EXPECT_EQ(t.text(0, 2), "a, b");
  EXPECT_EQ(t.where(1), "t.csv:4");
}

TEST(CsvTable, AUtf8ByteOrderMarkIsNotPartOfTheFirstColumnsName) {
  const auto t = CsvTable::parse("\xEF\xBB\xBFtime_s,speed_kmh\n0,0\n1,2\n", "bom.csv");
  EXPECT_EQ(t.header().front(), "time_s");
  EXPECT_EQ(t.numeric_column("speed_kmh").back(), 2.0);
}

TEST(CsvTable, RejectsNonNumericAndNonFiniteFieldsNamingTheLine) {
  EXPECT_THAT(message_of("a,b\n1,2\n3,x\n"), HasSubstr("t.csv:3"));
  for (const char* bad : {"nan", "inf", "-inf", "1e999", " ", "1.2.3", "0x10"}) {
    const auto t = CsvTable::parse(std::string("a,b\n") + bad + ",1\n", "t.csv");
    try {
      t.numeric_column("a");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("t.csv:2: column 'a'"));
    }
  }
}

TEST(CsvTable, RejectsEmptyHeaderOnlyMissingHeaderAndRaggedRows) {
  EXPECT_THAT(message_of(""), HasSubstr("empty file"));
  EXPECT_THAT(message_of("a,b\n"), HasSubstr("no data rows"));
  EXPECT_THAT(message_of("0,1\n1,2\n"), HasSubstr("t.csv:1: missing header"));
  EXPECT_THAT(message_of("a,b\n1,2,3\n"), HasSubstr("t.csv:2: 3 fields, header has 2"));
  EXPECT_THAT(message_of("a\n\"open\n"), HasSubstr("unterminated"));
  EXPECT_THAT(message_of(std::string("a\n1\0\n", 5)), HasSubstr("NUL"));
}

TEST(CsvTable, RefusesOversizedFileBeforeReadingIt) {
  test::TempDir dir;
  const auto big = dir.path() / "big.csv";
  std::filesystem::resize_file(dir.write("big.csv", "a\n"), 100u << 20);  // sparse 100 MB file
  try {
    CsvTable::read(big);
    FAIL() << "accepted a 100 MB file";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("more than the limit"));
  }
}

TEST(CsvTable, MissingColumnListsTheColumnsPresent) {
  const auto t = CsvTable::parse("a,b\n1,2\n", "t.csv");
  try {
    t.numeric_column("c");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t.csv: missing column 'c' (have a, b)");
  }
}

}  // namespace
}  // namespace hhv
