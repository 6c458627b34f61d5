// TestJson.cxx: the strict JSON parser and writer of the .trx header (DTIJson.h).
#include "DTIJson.h"

#include <gtest/gtest.h>

#include <string>

namespace
{
bool Parse(const std::string& text, dti::json::Value& v, std::string& error)
{
  return dti::json::Parse(text.data(), text.size(), v, error);
}
} // namespace

TEST(Json, ValuesOrderAndExactIntegers)
{
  dti::json::Value v;
  std::string error;
  ASSERT_TRUE(Parse(" {\"b\": [1, -2.5e3, true, null], \"a\": \"x\\u00e9\\ud83d\\ude00\\n\", "
                    "\"big\": 9007199254740993, \"n\": 9007199254740992, \"z\": -0} ",
    v, error))
    << error;
  ASSERT_EQ(v.members.size(), 5u);
  EXPECT_EQ(v.members[0].first, "b"); // the file's order, not sorted
  EXPECT_EQ(v.Find("b")->items[1].number, -2500.0);
  EXPECT_EQ(v.Find("a")->text, "x\xc3\xa9\xf0\x9f\x98\x80\n");
  EXPECT_TRUE(v.Find("n")->IsInteger());
  EXPECT_EQ(v.Find("n")->number, 9007199254740992.0);
  EXPECT_FALSE(v.Find("big")->IsInteger()); // beyond 2^53: not exact, not an integer
  EXPECT_FALSE(v.Find("b")->items[1].IsInteger() && v.Find("b")->items[1].number != -2500.0);
  // Written and read back to the same values.
  dti::json::Value back;
  ASSERT_TRUE(Parse(dti::json::Write(v), back, error)) << error;
  EXPECT_EQ(dti::json::Write(back), dti::json::Write(v));
  EXPECT_EQ(dti::json::Write(dti::json::Number(0.1)), "0.10000000000000001");
  EXPECT_EQ(dti::json::Write(dti::json::Number(1e12)), "1000000000000");
}

TEST(Json, StrictAndLimited)
{
  dti::json::Value v;
  std::string error;
  for (const char* bad : { "", "{", "{\"a\":1,}", "[1,]", "NaN", "Infinity", "01", "1.", ".5",
         "+1", "0x10", "1e", "\"\\x\"", "\"a\nb\"", "\"\\ud800\"", "{\"a\":1}{", "{a:1}",
         "{\"a\":1,\"a\":2}", "1e999", "tru", "[1 2]", "/*c*/1" })
    EXPECT_FALSE(Parse(bad, v, error)) << bad;
  EXPECT_TRUE(Parse(std::string(64, '[') + std::string(64, ']'), v, error)) << error;
  EXPECT_FALSE(Parse(std::string(65, '[') + std::string(65, ']'), v, error));
  EXPECT_NE(error.find("nested deeper than 64"), std::string::npos) << error;
  dti::json::ParseLimits small;
  small.maxBytes = 4;
  EXPECT_FALSE(dti::json::Parse("12345", 5, v, error, small));
  EXPECT_NE(error.find("more than the 4 allowed"), std::string::npos) << error;
}
