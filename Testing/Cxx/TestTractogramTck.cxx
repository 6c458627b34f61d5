// TestTractogramTck.cxx: MRtrix3 .tck / .tsf in the core (DTITck.cxx): what we write we parse
// to the bit, both byte orders, zero-vertex streamlines, repeated keys, the NaN / Inf
// separators' edge cases, and every bad input of these formats with its error.
#include "DTITractogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace
{
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

// A .tck in memory: `header` lines (without the magic, datatype and file), then the floats.
std::vector<unsigned char> TckBytes(const std::vector<float>& values, bool bigEndian = false,
  const std::string& keys = "", const char* magic = "mrtrix tracks")
{
  std::string head = std::string(magic) + "\n" + keys +
    "datatype: " + (bigEndian ? "Float32BE" : "Float32LE") + "\nfile: . 200\nEND\n";
  head.resize(200, '\0');
  std::vector<unsigned char> bytes(head.begin(), head.end());
  for (float v : values)
  {
    unsigned char b[4];
    std::memcpy(b, &v, 4);
    if (bigEndian)
      std::swap(b[0], b[3]), std::swap(b[1], b[2]);
    bytes.insert(bytes.end(), b, b + 4);
  }
  return bytes;
}

bool Parse(const std::vector<unsigned char>& bytes, dti::Tractogram& t, std::string& error,
  std::vector<std::string>* warnings = nullptr)
{
  dti::TractReadOptions options;
  options.warnings = warnings;
  return dti::ParseTck(bytes.data(), bytes.size(), "x.tck", t, error, options);
}

std::vector<float> Points(const dti::Tractogram& t)
{
  return std::vector<float>(t.positions.As<float>(), t.positions.As<float>() + 3 * t.Vertices());
}

std::vector<std::uint64_t> Offsets(const dti::Tractogram& t)
{
  return std::vector<std::uint64_t>(t.offsets.Data(), t.offsets.Data() + t.offsets.Size());
}

// The tractogram of `points` (3 values a vertex) split at `offsets`.
dti::Tractogram Make(const std::vector<float>& points, const std::vector<std::uint64_t>& offsets)
{
  dti::Tractogram t;
  t.positions.name = "Points";
  t.positions.components = 3;
  t.positions.bytes.ReserveExactly(4 * points.size());
  std::memcpy(t.positions.bytes.Data(), points.data(), 4 * points.size());
  t.positions.bytes.Resize(4 * points.size());
  for (std::uint64_t o : offsets)
    t.offsets.Push(o);
  return t;
}

std::string ErrorOf(const std::vector<unsigned char>& bytes)
{
  dti::Tractogram t;
  std::string error;
  EXPECT_FALSE(Parse(bytes, t, error));
  EXPECT_EQ(t.Streamlines(), 0u); // nothing half-read is left
  return error;
}

std::vector<unsigned char> FileBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
}
} // namespace

TEST(TractogramTck, ParsesStreamlinesAndZeroVertexOnes)
{
  // NaN ends a streamline (two in a row: a zero-vertex one), Inf the file.
  const std::vector<float> body = { kNaN, kNaN, kNaN, 1, 2, 3, 4, 5, 6, kNaN, kNaN, kNaN, kNaN,
    kNaN, kNaN, -7.5f, 8, 9, kNaN, kNaN, kNaN, kInf, kInf, kInf };
  dti::Tractogram t;
  std::string error;
  ASSERT_TRUE(Parse(TckBytes(body), t, error)) << error;
  EXPECT_EQ(Offsets(t), (std::vector<std::uint64_t>{ 0, 0, 2, 2, 3 }));
  EXPECT_EQ(Points(t), (std::vector<float>{ 1, 2, 3, 4, 5, 6, -7.5f, 8, 9 }));
  EXPECT_FALSE(t.reference.valid);
}

TEST(TractogramTck, BigEndianGivesTheSameBits)
{
  const std::vector<float> body = { 0.1f, -2.5e-8f, 3e7f, 1e-40f, 5, 6, kNaN, kNaN, kNaN, kInf,
    kInf, kInf };
  dti::Tractogram le, be;
  std::string error;
  ASSERT_TRUE(Parse(TckBytes(body, false), le, error)) << error;
  ASSERT_TRUE(Parse(TckBytes(body, true), be, error)) << error;
  ASSERT_EQ(le.Vertices(), 2u);
  EXPECT_EQ(std::memcmp(le.positions.bytes.Data(), be.positions.bytes.Data(), 24), 0);
  EXPECT_EQ(std::memcmp(le.positions.bytes.Data(), body.data(), 24), 0); // subnormal kept
}

TEST(TractogramTck, SeparatorsOfAnySignAndPayload)
{
  // -NaN, NaN with payloads and -Inf are separators too (only the class of each value counts).
  std::uint32_t nanBits = 0xffc01234u, infBits = 0xff800000u;
  float nan2, ninf;
  std::memcpy(&nan2, &nanBits, 4);
  std::memcpy(&ninf, &infBits, 4);
  dti::Tractogram t;
  std::string error;
  ASSERT_TRUE(Parse(TckBytes({ 1, 2, 3, nan2, kNaN, -kNaN, ninf, kInf, ninf }), t, error)) << error;
  EXPECT_EQ(Offsets(t), (std::vector<std::uint64_t>{ 0, 1 }));
}

TEST(TractogramTck, RepeatedKeysKeptInOrderWithNumbers)
{
  dti::Tractogram t;
  std::string error;
  ASSERT_TRUE(Parse(TckBytes({ kInf, kInf, kInf }, false,
                      "roi: seed a.mif\nstep_size: 0.5\nroi: mask b.mif\ncount: 0000000000\n"
                      "timestamp: 1797611199.3897302151\n"),
    t, error))
    << error;
  std::vector<std::string> keys, texts;
  for (const auto& e : t.header)
    keys.push_back(e.key), texts.push_back(e.text);
  EXPECT_EQ(keys, (std::vector<std::string>{ "roi", "step_size", "roi", "count", "timestamp",
                    "datatype", "file" }));
  EXPECT_EQ(texts[2], "mask b.mif");
  EXPECT_EQ(t.header[1].numbers, (std::vector<double>{ 0.5 }));
  EXPECT_EQ(t.header[3].numbers, (std::vector<double>{ 0 }));
  EXPECT_TRUE(t.header[4].numbers.empty()) << "20 digits do not survive a double: kept as text";
  EXPECT_EQ(t.Streamlines(), 0u);
}

TEST(TractogramTck, LastStreamlineWithoutNaNIsKeptWithAWarning)
{
  dti::Tractogram t;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(Parse(TckBytes({ 1, 2, 3, 4, 5, 6, kInf, kInf, kInf }), t, error, &warnings));
  EXPECT_EQ(Offsets(t), (std::vector<std::uint64_t>{ 0, 2 }));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no NaN triplet"), std::string::npos) << warnings[0];
}

TEST(TractogramTck, CountDisagreeingIsAWarning)
{
  dti::Tractogram t;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(Parse(TckBytes({ 1, 2, 3, kNaN, kNaN, kNaN, kInf, kInf, kInf }, false, "count: 5\n"),
    t, error, &warnings));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("count is 5 but the file holds 1"), std::string::npos);
}

TEST(TractogramTck, BadInputsSayWhatIsWrong)
{
  const std::vector<float> ok = { 1, 2, 3, kNaN, kNaN, kNaN, kInf, kInf, kInf };
  auto expect = [](const std::vector<unsigned char>& bytes, const char* words) {
    const std::string error = ErrorOf(bytes);
    EXPECT_NE(error.find("x.tck"), std::string::npos) << error;
    EXPECT_NE(error.find(words), std::string::npos) << error;
  };
  expect(TckBytes(ok, false, "", "mrtrix image"), "not an MRtrix3 .tck");
  expect({}, "empty file");
  std::vector<unsigned char> noEnd = TckBytes(ok);
  noEnd.resize(40);
  expect(noEnd, "no END line");
  expect(TckBytes({ 1, 2, 3, kNaN, kNaN }), "without the Inf triplet"); // truncated
  expect(TckBytes({ 1, 2, 3 }), "without the Inf triplet");
  expect(TckBytes({ 1, kNaN, 3, kInf, kInf, kInf }), "mixes finite, NaN and Inf");
  expect(TckBytes({ kNaN, kNaN, kInf }), "mixes finite, NaN and Inf");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::vector<unsigned char> bytes = TckBytes(ok);
    std::string text(bytes.begin(), bytes.end());
    text.replace(text.find(from), from.size(), to);
    return std::vector<unsigned char>(text.begin(), text.end());
  };
  expect(replaced("Float32LE", "Float64LE"), "expected Float32LE or Float32BE");
  expect(replaced("datatype: Float32LE", "dataty_e: Float32LE"), "lacks 'datatype'");
  expect(replaced("file: . 200", "file: . 9999"), "past the end of the file");
  expect(replaced("file: . 200", "file: . 020"), "inside the header");
  expect(replaced("file: . 200", "file: x.dat 0"), "expected 'file: . OFFSET'");
  expect(replaced("file: . 200", "file . 200"), "is not 'key: value'");
}

TEST(TractogramTck, CountsFromTheHeaderAreNotTrusted)
{
  // A count of 10^12 streamlines reserves nothing: the body's size bounds what is read.
  dti::Tractogram t;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(Parse(TckBytes({ kInf, kInf, kInf }, false, "count: 1000000000000\n"), t, error,
    &warnings));
  EXPECT_EQ(t.Streamlines(), 0u);
  EXPECT_EQ(warnings.size(), 1u);
}

TEST(TractogramTck, MemoryLimitAndAbort)
{
  std::vector<float> body(3 * (1 << 20) + 3, 1.0f);
  std::fill(body.end() - 3, body.end(), kInf);
  const std::vector<unsigned char> bytes = TckBytes(body);
  dti::Tractogram t;
  std::string error;
  dti::TractReadOptions options;
  options.memoryLimit = 1 << 20;
  EXPECT_FALSE(dti::ParseTck(bytes.data(), bytes.size(), "x.tck", t, error, options));
  EXPECT_NE(error.find("more than the 1 MiB allowed"), std::string::npos) << error;
  options.memoryLimit = 0;
  int calls = 0;
  options.progress = [&calls](double) { return ++calls < 1; };
  EXPECT_FALSE(dti::ParseTck(bytes.data(), bytes.size(), "x.tck", t, error, options));
  EXPECT_EQ(error, "aborted");
  EXPECT_EQ(t.Vertices(), 0u);
}

TEST(TractogramTck, WhatWeWriteWeReadToTheBit)
{
  const std::vector<float> points = { 0.1f, -1e-38f, 123456.789f, 1e-45f, -0.0f, 7, 8, 9, 10 };
  dti::Tractogram t = Make(points, { 0, 0, 2, 3, 3 });
  t.header.push_back({ "roi", "seed a.mif", {} });
  t.header.push_back({ "roi", "mask b.mif", {} });
  t.header.push_back({ "count", "99", { 99 } }); // replaced by the real count
  const std::string path = testing::TempDir() + "dti_tck_roundtrip.tck";
  std::string error;
  ASSERT_TRUE(dti::WriteTck(path, t, error)) << error;
  dti::Tractogram back;
  std::vector<std::string> warnings;
  ASSERT_TRUE(Parse(FileBytes(path), back, error, &warnings)) << error;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(Offsets(back), Offsets(t));
  ASSERT_EQ(back.Vertices(), 3u);
  EXPECT_EQ(std::memcmp(back.positions.bytes.Data(), points.data(), 36), 0);
  std::vector<std::string> keys;
  for (const auto& e : back.header)
    keys.push_back(e.key + "=" + e.text);
  EXPECT_EQ(keys, (std::vector<std::string>{ "roi=seed a.mif", "roi=mask b.mif", "count=4",
                    "datatype=Float32LE", "file=. " + std::to_string(FileBytes(path).size() - 96) }));
  std::remove(path.c_str());
}

TEST(TractogramTck, WriterRefusesWhatTckCannotHold)
{
  dti::Tractogram t = Make({ 1, kNaN, 3 }, { 0, 1 });
  std::string error;
  EXPECT_FALSE(dti::WriteTck(testing::TempDir() + "dti_nan.tck", t, error));
  EXPECT_NE(error.find("not finite"), std::string::npos) << error;
  dti::Tractogram bad = Make({ 1, 2, 3 }, { 0, 2 });
  EXPECT_FALSE(dti::WriteTck(testing::TempDir() + "dti_bad.tck", bad, error));
  EXPECT_NE(error.find("do not span"), std::string::npos) << error;
  EXPECT_FALSE(dti::WriteTck("/nonexistent-dir/x.tck", Make({ 1, 2, 3 }, { 0, 1 }), error));
  EXPECT_NE(error.find("cannot write /nonexistent-dir/x.tck"), std::string::npos) << error;
}

TEST(TractogramTsf, RoundTripAndMismatches)
{
  const dti::Tractogram t = Make({ 1, 2, 3, 4, 5, 6, 7, 8, 9 }, { 0, 2, 2, 3 });
  dti::TractArray values;
  values.name = "fa";
  const float v[3] = { 0.25f, 1e-30f, -3 };
  values.bytes.ReserveExactly(12);
  std::memcpy(values.bytes.Data(), v, 12);
  values.bytes.Resize(12);
  const std::string path = testing::TempDir() + "dti_tsf_roundtrip.tsf";
  std::string error;
  ASSERT_TRUE(dti::WriteTsf(path, t, values, error)) << error;
  dti::TractArray back;
  ASSERT_TRUE(dti::ReadTsf(path, t, back, error)) << error;
  ASSERT_EQ(back.Tuples(), 3u);
  EXPECT_EQ(std::memcmp(back.bytes.Data(), v, 12), 0);
  std::remove(path.c_str());

  auto parse = [&](const std::vector<float>& body) {
    const std::vector<unsigned char> bytes = TckBytes(body, false, "", "mrtrix track scalars");
    dti::TractArray out;
    const bool ok = dti::ParseTsf(bytes.data(), bytes.size(), "x.tsf", t, out, error);
    return ok ? std::string() : error;
  };
  EXPECT_EQ(parse({ 1, 2, kNaN, kNaN, 3, kNaN, kInf }), "");
  EXPECT_NE(parse({ 1, kNaN, kNaN, 3, kNaN, kInf }).find("streamline 0 ends after 1 values"),
    std::string::npos);
  EXPECT_NE(parse({ 1, 2, 3, kNaN, kNaN, 3, kNaN, kInf }).find("more values than the 2"),
    std::string::npos);
  EXPECT_NE(parse({ 1, 2, kNaN, kNaN, 3, kNaN, kNaN, kInf }).find("only 3 streamlines"),
    std::string::npos);
  EXPECT_NE(parse({ 1, 2, kNaN, kNaN, kInf }).find("2 streamlines of values"), std::string::npos);
  EXPECT_EQ(parse({ 1, 2, kNaN, kNaN, 3, kNaN }), "") << "tcksample writes no Inf at the end";
  EXPECT_NE(parse({ 1, 2, kNaN, kNaN, 3 }).find("end after 2 of the 3 streamlines"),
    std::string::npos);
  const std::vector<unsigned char> tck = TckBytes({ kInf, kInf, kInf });
  dti::TractArray out;
  EXPECT_FALSE(dti::ParseTsf(tck.data(), tck.size(), "x.tsf", t, out, error));
  EXPECT_NE(error.find("not an MRtrix3 .tsf"), std::string::npos) << error;
}
