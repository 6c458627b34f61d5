// TestTractogramTrx.cxx: the .trx reader and writer of the core (DTITrx.cxx, DTITrxWrite.cxx).
//
// Files are built here entry by entry (stored with dti::zip::Writer, deflated with zlib), so
// that each test controls exactly what the reader sees: N and N + 1 offsets, float16, the
// directory form, and the bad inputs (truncation, counts that disagree, offsets that
// decrease or run past the end, 10^12 streamlines, deflated entries, malformed JSON).
#include "DTITractogram.h"
#include "DTIZip.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace
{
using Bytes = std::vector<unsigned char>;

std::string TempPath(const std::string& leaf)
{
  static const std::string dir = [] {
    char pattern[] = "/tmp/dtitrx-test-XXXXXX";
    return std::string(::mkdtemp(pattern));
  }();
  return dir + "/" + leaf;
}

template <class T>
Bytes Raw(const std::vector<T>& values)
{
  Bytes b(values.size() * sizeof(T));
  if (!b.empty())
    std::memcpy(b.data(), values.data(), b.size());
  return b;
}

Bytes Text(const std::string& s)
{
  return Bytes(s.begin(), s.end());
}

std::string HeaderJson(std::uint64_t streamlines, std::uint64_t vertices)
{
  return "{\"DIMENSIONS\": [10, 20, 30], \"VOXEL_TO_RASMM\": [[-2, 0, 0, 10], [0, 2, 0, -20], "
         "[0, 0, 2.5, 30.25], [0, 0, 0, 1]], \"NB_VERTICES\": " +
    std::to_string(vertices) + ", \"NB_STREAMLINES\": " + std::to_string(streamlines) + "}";
}

Bytes Deflate(const Bytes& in)
{
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 9, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  Bytes out(deflateBound(&z, in.size()));
  z.next_in = const_cast<Bytef*>(in.data());
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// A zip of the entries, in order, stored; names in `deflated` are deflated (local and central
// headers written by hand: the writer only stores).
Bytes Zip(const std::vector<std::pair<std::string, Bytes>>& entries,
  const std::vector<std::string>& deflated = {})
{
  Bytes zip, central;
  auto put = [](Bytes& b, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i)
      b.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  for (const auto& e : entries)
  {
    const bool deflate = std::find(deflated.begin(), deflated.end(), e.first) != deflated.end();
    const Bytes data = deflate ? Deflate(e.second) : e.second;
    const std::uint32_t crc = dti::zip::Crc32(0, e.second.data(), e.second.size());
    const std::size_t local = zip.size();
    put(zip, 0x04034b50, 4);
    put(zip, 20, 2);
    put(zip, 0, 2);
    put(zip, deflate ? 8 : 0, 2);
    put(zip, 0, 4);
    put(zip, crc, 4);
    put(zip, data.size(), 4);
    put(zip, e.second.size(), 4);
    put(zip, e.first.size(), 2);
    put(zip, 0, 2);
    zip.insert(zip.end(), e.first.begin(), e.first.end());
    zip.insert(zip.end(), data.begin(), data.end());
    put(central, 0x02014b50, 4);
    put(central, 20, 2);
    put(central, 20, 2);
    put(central, 0, 2);
    put(central, deflate ? 8 : 0, 2);
    put(central, 0, 4);
    put(central, crc, 4);
    put(central, data.size(), 4);
    put(central, e.second.size(), 4);
    put(central, e.first.size(), 2);
    put(central, 0, 2 * 4);
    put(central, 0, 4);
    put(central, local, 4);
    central.insert(central.end(), e.first.begin(), e.first.end());
  }
  const std::size_t offset = zip.size();
  zip.insert(zip.end(), central.begin(), central.end());
  put(zip, 0x06054b50, 4);
  put(zip, 0, 4);
  put(zip, entries.size(), 2);
  put(zip, entries.size(), 2);
  put(zip, central.size(), 4);
  put(zip, offset, 4);
  put(zip, 0, 2);
  return zip;
}

// A small valid tractogram's entries: 3 streamlines (4, 0 and 2 vertices) with N + 1 offsets.
std::vector<std::pair<std::string, Bytes>> SmallEntries()
{
  const std::vector<float> positions{ 0, 0, 0, 1, 0, 0, 2, 0.5f, 0, 3, 1, -1, 5, 5, 5, 6, 6, 6.5f };
  return { { "header.json", Text(HeaderJson(3, 6)) },
    { "positions.3.float32", Raw(positions) },
    { "offsets.uint64", Raw(std::vector<std::uint64_t>{ 0, 4, 4, 6 }) },
    { "dpv/fa.float32", Raw(std::vector<float>{ 0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f }) },
    { "dps/algo.uint8", Raw(std::vector<std::uint8_t>{ 7, 8, 9 }) },
    { "groups/CST.uint32", Raw(std::vector<std::uint32_t>{ 0, 2 }) } };
}

bool Parse(const Bytes& zip, dti::Tractogram& out, std::string& error,
  std::vector<std::string>* warnings = nullptr)
{
  dti::TractReadOptions options;
  options.warnings = warnings;
  return dti::ParseTrxZip(zip.data(), zip.size(), "t.trx", out, error, options);
}

// The error for the small tractogram with one entry replaced (or added).
std::string ErrorWith(const std::string& name, const Bytes& data)
{
  auto entries = SmallEntries();
  bool replaced = false;
  for (auto& e : entries)
    if (e.first == name)
      e.second = data, replaced = true;
  if (!replaced)
    entries.emplace_back(name, data);
  dti::Tractogram t;
  std::string error;
  EXPECT_FALSE(Parse(Zip(entries), t, error)) << name;
  return error;
}

bool Same(const dti::TractArray& a, const dti::TractArray& b)
{
  return a.name == b.name && a.components == b.components && a.type == b.type &&
    a.bytes.Size() == b.bytes.Size() &&
    (a.bytes.Size() == 0 || std::memcmp(a.bytes.Data(), b.bytes.Data(), a.bytes.Size()) == 0);
}

template <class T>
dti::TractArray Array(const std::string& name, int components, dti::TractValueType type,
  std::size_t tuples, double scale)
{
  dti::TractArray a;
  a.name = name;
  a.components = components;
  a.type = type;
  const std::size_t n = tuples * components;
  EXPECT_TRUE(a.bytes.ReserveExactly(n * sizeof(T)));
  a.bytes.Resize(n * sizeof(T));
  for (std::size_t i = 0; i < n; ++i)
    a.As<T>()[i] = static_cast<T>(scale * (static_cast<double>(i) - n / 3.0) + 1.0 / 3.0);
  return a;
}

dti::Tractogram EveryType(dti::TractValueType positions)
{
  using VT = dti::TractValueType;
  dti::Tractogram t;
  const std::vector<std::uint64_t> offsets{ 0, 3, 3, 10, 11 };
  for (std::uint64_t o : offsets)
    EXPECT_TRUE(t.offsets.Push(o));
  const std::size_t v = 11, n = 4;
  t.positions = positions == VT::Float64 ? Array<double>("Points", 3, VT::Float64, v, 0.1)
                                         : Array<float>("Points", 3, VT::Float32, v, 0.1);
  t.pointData.push_back(Array<std::int8_t>("i8", 1, VT::Int8, v, 7));
  t.pointData.push_back(Array<std::uint8_t>("u8", 2, VT::UInt8, v, 5));
  t.pointData.push_back(Array<std::int16_t>("i16", 1, VT::Int16, v, 999));
  t.pointData.push_back(Array<std::uint16_t>("u16", 1, VT::UInt16, v, 999));
  t.pointData.push_back(Array<std::int32_t>("i32", 1, VT::Int32, v, 1e8));
  t.pointData.push_back(Array<std::uint32_t>("u32", 1, VT::UInt32, v, 1e8));
  t.pointData.push_back(Array<std::int64_t>("i64", 1, VT::Int64, v, 1e17));
  t.pointData.push_back(Array<std::uint64_t>("u64", 1, VT::UInt64, v, 1e17));
  t.pointData.push_back(Array<float>("f32", 9, VT::Float32, v, 1e-3));
  t.pointData.push_back(Array<double>("f64", 3, VT::Float64, v, 1e-9));
  t.cellData.push_back(Array<std::int8_t>("ci8", 1, VT::Int8, n, 3));
  t.cellData.push_back(Array<std::uint64_t>("cu64", 2, VT::UInt64, n, 1e15));
  t.cellData.push_back(Array<double>("cf64", 1, VT::Float64, n, 1e-7));
  t.cellData.push_back(Array<float>("cf32", 4, VT::Float32, n, 0.25));
  dti::TractGroup g;
  g.name = "left";
  EXPECT_TRUE(g.members.Push(1) && g.members.Push(3));
  t.groups.push_back(std::move(g));
  t.groups.emplace_back();
  t.groups.back().name = "empty";
  t.reference.valid = true;
  t.reference.dimensions = { 91, 109, 91 };
  t.reference.voxelToRas = { -2, 0, 0, 90, 0, 2, 0, -126, 0, 0, 2, -72, 0, 0, 0, 1 };
  return t;
}

void ExpectSame(const dti::Tractogram& a, const dti::Tractogram& b)
{
  ASSERT_EQ(a.offsets.Size(), b.offsets.Size());
  for (std::size_t i = 0; i < a.offsets.Size(); ++i)
    EXPECT_EQ(a.offsets[i], b.offsets[i]);
  EXPECT_TRUE(Same(a.positions, b.positions));
  ASSERT_EQ(a.pointData.size(), b.pointData.size());
  for (std::size_t i = 0; i < a.pointData.size(); ++i)
    EXPECT_TRUE(Same(a.pointData[i], b.pointData[i])) << a.pointData[i].name;
  ASSERT_EQ(a.cellData.size(), b.cellData.size());
  for (std::size_t i = 0; i < a.cellData.size(); ++i)
    EXPECT_TRUE(Same(a.cellData[i], b.cellData[i])) << a.cellData[i].name;
  ASSERT_EQ(a.groups.size(), b.groups.size());
  for (std::size_t i = 0; i < a.groups.size(); ++i)
  {
    EXPECT_EQ(a.groups[i].name, b.groups[i].name);
    ASSERT_EQ(a.groups[i].members.Size(), b.groups[i].members.Size());
    for (std::size_t k = 0; k < a.groups[i].members.Size(); ++k)
      EXPECT_EQ(a.groups[i].members[k], b.groups[i].members[k]);
  }
  EXPECT_EQ(a.reference.dimensions, b.reference.dimensions);
  EXPECT_EQ(a.reference.voxelToRas, b.reference.voxelToRas);
}

Bytes ReadFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::map<std::string, dti::zip::Entry> EntriesOf(const Bytes& zip)
{
  std::vector<dti::zip::Entry> entries;
  std::string error;
  EXPECT_TRUE(dti::zip::ReadDirectory(zip.data(), zip.size(), "z", entries, error)) << error;
  std::map<std::string, dti::zip::Entry> byName;
  for (const auto& e : entries)
    byName[e.name] = e;
  return byName;
}
} // namespace

TEST(TractogramTrx, WriteReadEveryTypeExactly)
{
  for (const auto positions : { dti::TractValueType::Float32, dti::TractValueType::Float64 })
    for (const bool offsets64 : { false, true })
    {
      const dti::Tractogram t = EveryType(positions);
      const std::string path = TempPath("every.trx");
      std::string error;
      dti::TractWriteOptions options;
      options.offsets64 = offsets64;
      ASSERT_TRUE(dti::WriteTrx(path, t, error, options)) << error;
      const auto entries = EntriesOf(ReadFile(path));
      EXPECT_EQ(entries.count(offsets64 ? "offsets.uint64" : "offsets.uint32"), 1u);
      EXPECT_EQ(entries.count(positions == dti::TractValueType::Float64 ? "positions.3.float64"
                                                                        : "positions.3.float32"),
        1u);
      for (const char* name : { "dpv/u8.2.uint8", "dpv/f32.9.float32", "dps/cu64.2.uint64",
             "dps/ci8.int8", "groups/left.uint32", "groups/empty.uint32", "header.json" })
        EXPECT_EQ(entries.count(name), 1u) << name;
      for (const auto& e : entries)
        EXPECT_EQ(e.second.method, 0) << e.first << " must be stored";
      dti::Tractogram back;
      ASSERT_TRUE(dti::ReadTrx(path, back, error)) << error;
      ExpectSame(t, back);
      EXPECT_EQ(back.reference.voxelOrder, "LAS");
      EXPECT_DOUBLE_EQ(back.reference.voxelSize[0], 2.0);
      ASSERT_FALSE(back.header.empty());
      EXPECT_EQ(back.header[0].key, "VOXEL_TO_RASMM");
      EXPECT_EQ(back.header[0].numbers.size(), 16u);
      EXPECT_EQ(back.header[0].numbers[3], 90.0);
    }
}

TEST(TractogramTrx, OffsetsWithNOrNPlusOneEntries)
{
  for (const bool uint32 : { false, true })
    for (const bool withEnd : { false, true })
    {
      auto entries = SmallEntries();
      std::vector<std::uint64_t> offsets{ 0, 4, 4 };
      if (withEnd)
        offsets.push_back(6);
      entries[2] = uint32 ? std::make_pair(std::string("offsets.uint32"),
                              Raw(std::vector<std::uint32_t>(offsets.begin(), offsets.end())))
                          : std::make_pair(std::string("offsets.uint64"), Raw(offsets));
      dti::Tractogram t;
      std::string error;
      ASSERT_TRUE(Parse(Zip(entries), t, error)) << error;
      ASSERT_EQ(t.offsets.Size(), 4u);
      EXPECT_EQ(t.offsets[1], 4u);
      EXPECT_EQ(t.offsets[2], 4u); // the zero-vertex streamline is kept
      EXPECT_EQ(t.offsets[3], 6u);
      EXPECT_EQ(t.Vertices(), 6u);
      ASSERT_EQ(t.pointData.size(), 1u);
      EXPECT_EQ(t.pointData[0].name, "fa");
      ASSERT_EQ(t.cellData.size(), 1u);
      EXPECT_EQ(t.cellData[0].As<std::uint8_t>()[2], 9);
      ASSERT_EQ(t.groups.size(), 1u);
      EXPECT_EQ(t.groups[0].members[1], 2u);
    }
}

TEST(TractogramTrx, DirectoryForm)
{
  const std::string dir = TempPath("dir.trx");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  for (const char* sub : { "/dpv", "/dps", "/groups", "/dpg", "/dpg/CST" })
    ASSERT_EQ(::mkdir((dir + sub).c_str(), 0755), 0);
  auto entries = SmallEntries();
  entries.emplace_back("dpg/CST/mean.float32", Raw(std::vector<float>{ 1.0f }));
  for (const auto& e : entries)
  {
    std::ofstream out(dir + "/" + e.first, std::ios::binary);
    out.write(reinterpret_cast<const char*>(e.second.data()), e.second.size());
  }
  EXPECT_EQ(dti::TractogramFormatOf(dir), "trx");
  dti::Tractogram fromDir, fromZip;
  std::string error;
  std::vector<std::string> warnings;
  dti::TractReadOptions options;
  options.warnings = &warnings;
  ASSERT_TRUE(dti::ReadTrx(dir, fromDir, error, options)) << error;
  ASSERT_TRUE(Parse(Zip(SmallEntries()), fromZip, error)) << error;
  ExpectSame(fromZip, fromDir);
  ASSERT_EQ(warnings.size(), 1u); // dpg is said to be ignored, once
  EXPECT_NE(warnings[0].find("dpg"), std::string::npos);
}

TEST(TractogramTrx, Float16WidenedExactly)
{
  // float16 bit patterns and their values, computed independently of the reader.
  const std::vector<std::uint16_t> half{ 0x3C00, 0xC100, 0x7BFF, 0x0400, 0x0001, 0x03FF, 0x8000,
    0x3555, 0x0000 };
  const std::vector<float> value{ 1.0f, -2.5f, 65504.0f, std::ldexp(1.0f, -14),
    std::ldexp(1.0f, -24), std::ldexp(1023.0f, -24), -0.0f, std::ldexp(1365.0f, -12),
    0.0f };
  auto entries = SmallEntries();
  entries[0].second = Text(HeaderJson(1, 3));
  entries[1] = { "positions.3.float16", Raw(half) };
  entries[2] = { "offsets.uint32", Raw(std::vector<std::uint32_t>{ 0, 3 }) };
  entries[3] = { "dpv/fa.float16", Raw(std::vector<std::uint16_t>{ 0x3C00, 0x7C00, 0x3800 }) };
  entries[4] = { "dps/algo.uint8", Raw(std::vector<std::uint8_t>{ 1 }) };
  entries[5] = { "groups/CST.uint32", Raw(std::vector<std::uint32_t>{ 0 }) };
  dti::Tractogram t;
  std::string error;
  ASSERT_TRUE(Parse(Zip(entries), t, error)) << error;
  ASSERT_EQ(t.positions.type, dti::TractValueType::Float32);
  ASSERT_EQ(t.Vertices(), 3u);
  for (std::size_t i = 0; i < value.size(); ++i)
  {
    std::uint32_t got, want;
    std::memcpy(&got, t.positions.As<float>() + i, 4);
    std::memcpy(&want, &value[i], 4);
    EXPECT_EQ(got, want) << "float16 0x" << std::hex << half[i];
  }
  ASSERT_EQ(t.pointData[0].type, dti::TractValueType::Float32);
  EXPECT_TRUE(std::isinf(t.pointData[0].As<float>()[1])); // data per vertex keeps its Inf
  EXPECT_EQ(t.pointData[0].As<float>()[2], 0.5f);
  // A non-finite position is an error, not a fiber through infinity.
  entries[1].second = Raw(std::vector<std::uint16_t>{ 0, 0, 0, 0, 0x7E00, 0, 0, 0, 0 });
  EXPECT_FALSE(Parse(Zip(entries), t, error));
  EXPECT_NE(error.find("vertex 1 has a non-finite coordinate"), std::string::npos) << error;
}

TEST(TractogramTrx, DeflatedEntriesInflatedWithinTheirDeclaredSize)
{
  const auto entries = SmallEntries();
  dti::Tractogram stored, deflated;
  std::string error;
  ASSERT_TRUE(Parse(Zip(entries), stored, error)) << error;
  ASSERT_TRUE(Parse(Zip(entries, { "header.json", "positions.3.float32", "offsets.uint64",
                          "dpv/fa.float32", "groups/CST.uint32" }),
    deflated, error))
    << error;
  ExpectSame(stored, deflated);
  // Corrupt data, a wrong CRC and a size deflate cannot produce.
  Bytes zip = Zip(entries, { "positions.3.float32" });
  const auto e = EntriesOf(zip).at("positions.3.float32");
  Bytes corrupt = zip;
  corrupt[e.dataOffset] ^= 0xFF;
  corrupt[e.dataOffset + 1] ^= 0xFF;
  EXPECT_FALSE(Parse(corrupt, deflated, error));
  EXPECT_NE(error.find("positions.3.float32"), std::string::npos) << error;
  Bytes badCrc = zip;
  badCrc[e.dataOffset - 30 - e.name.size() + 14] ^= 1; // local header only: ignored
  ASSERT_TRUE(Parse(badCrc, deflated, error)) << error;
  // The central directory's CRC (16 bytes into the central header of entry 2).
  std::size_t central = zip.size() - 22;
  std::uint32_t directory;
  std::memcpy(&directory, &zip[central + 16], 4);
  for (std::size_t at = directory; at + 4 < central; ++at)
    if (std::memcmp(&zip[at], "PK\1\2", 4) == 0 &&
      std::memcmp(&zip[at + 46], "positions", 9) == 0)
    {
      Bytes wrong = zip;
      wrong[at + 16] ^= 1;
      EXPECT_FALSE(Parse(wrong, deflated, error));
      EXPECT_NE(error.find("CRC"), std::string::npos) << error;
      Bytes huge = zip; // uncompressed size 0xFFFFFF00 from a few dozen bytes
      huge[at + 24] = 0x00, huge[at + 25] = huge[at + 26] = huge[at + 27] = 0xFF;
      EXPECT_FALSE(Parse(huge, deflated, error));
      EXPECT_NE(error.find("holds 4294967040 bytes"), std::string::npos) << error;
    }
}

TEST(TractogramTrx, EveryTruncationFailsCleanly)
{
  const Bytes zip = Zip(SmallEntries());
  dti::Tractogram t;
  std::string error;
  ASSERT_TRUE(Parse(zip, t, error)) << error;
  for (std::size_t n = 0; n < zip.size(); ++n)
  {
    const Bytes cut(zip.begin(), zip.begin() + n);
    error.clear();
    EXPECT_FALSE(Parse(cut, t, error)) << n;
    EXPECT_EQ(error.rfind("t.trx: ", 0), 0u) << n << ": " << error;
  }
}

TEST(TractogramTrx, CountsThatDisagreeWithTheEntries)
{
  std::string e = ErrorWith("header.json", Text(HeaderJson(3, 7)));
  EXPECT_NE(e.find("positions.3.float32 holds 72 bytes"), std::string::npos) << e;
  EXPECT_NE(e.find("NB_VERTICES is 7"), std::string::npos) << e;
  // 10^12 streamlines: refused on offsets' size, before anything of that size is reserved.
  e = ErrorWith("header.json", Text(HeaderJson(1000000000000ull, 6)));
  EXPECT_NE(e.find("offsets.uint64 holds 32 bytes"), std::string::npos) << e;
  e = ErrorWith("header.json", Text(HeaderJson(3, 6000000000000ull)));
  EXPECT_NE(e.find("NB_VERTICES is 6000000000000"), std::string::npos) << e;
  e = ErrorWith("header.json", Text("{\"NB_STREAMLINES\": 3, \"NB_VERTICES\": -6}"));
  EXPECT_NE(e.find("not a non-negative integer"), std::string::npos) << e;
  e = ErrorWith("header.json", Text("{\"NB_STREAMLINES\": 3.5, \"NB_VERTICES\": 6}"));
  EXPECT_NE(e.find("NB_STREAMLINES is 3.5"), std::string::npos) << e;
  e = ErrorWith("header.json", Text("{\"NB_STREAMLINES\": 3.0, \"NB_VERTICES\": 6}"));
  EXPECT_NE(e.find("NB_STREAMLINES is 3"), std::string::npos) << e;
  e = ErrorWith("header.json", Text("{\"NB_STREAMLINES\": 3}"));
  EXPECT_NE(e.find("no NB_VERTICES"), std::string::npos) << e;
  e = ErrorWith("dpv/fa.float32", Raw(std::vector<float>{ 1, 2, 3 }));
  EXPECT_NE(e.find("dpv/fa.float32 holds 12 bytes"), std::string::npos) << e;
  e = ErrorWith("dps/algo.uint8", Raw(std::vector<std::uint8_t>{ 1, 2, 3, 4 }));
  EXPECT_NE(e.find("NB_STREAMLINES is 3"), std::string::npos) << e;
  e = ErrorWith("groups/CST.uint32", Raw(std::vector<std::uint32_t>{ 0, 3 }));
  EXPECT_NE(e.find("member 1 is streamline 3, but there are 3"), std::string::npos) << e;
  e = ErrorWith("groups/CST.uint16", Raw(std::vector<std::uint16_t>{ 0 }));
  EXPECT_NE(e.find("groups/NAME.uint32"), std::string::npos) << e;
  e = ErrorWith("dpv/x.complex64", Raw(std::vector<float>{ 1 }));
  EXPECT_NE(e.find("unknown dtype 'complex64'"), std::string::npos) << e;
  e = ErrorWith("positions.2.float32", Raw(std::vector<float>(12)));
  EXPECT_NE(e.find("two positions entries"), std::string::npos) << e;
}

TEST(TractogramTrx, OffsetsNotIncreasingOrPastTheEnd)
{
  using V = std::vector<std::uint64_t>;
  std::string e = ErrorWith("offsets.uint64", Raw(V{ 0, 4, 3, 6 }));
  EXPECT_NE(e.find("offset 2 (3) is less than the one before it (4)"), std::string::npos) << e;
  e = ErrorWith("offsets.uint64", Raw(V{ 0, 7, 7 }));
  EXPECT_NE(e.find("offset 1 (7) is past the end (NB_VERTICES 6)"), std::string::npos) << e;
  e = ErrorWith("offsets.uint64", Raw(V{ 0, 4, 4, 5 }));
  EXPECT_NE(e.find("last entry (5) is not NB_VERTICES (6)"), std::string::npos) << e;
  e = ErrorWith("offsets.uint64", Raw(V{ 1, 4, 4 }));
  EXPECT_NE(e.find("starts at vertex 1, not 0"), std::string::npos) << e;
  e = ErrorWith("offsets.uint64", Raw(V{ 0, 4 }));
  EXPECT_NE(e.find("offsets.uint64 holds 16 bytes"), std::string::npos) << e;
  auto entries = SmallEntries();
  entries[2] = { "offsets.int32", Raw(std::vector<std::int32_t>{ 0, 4, 4 }) };
  dti::Tractogram t;
  EXPECT_FALSE(Parse(Zip(entries), t, e));
  EXPECT_NE(e.find("offsets must be offsets.uint32 or offsets.uint64"), std::string::npos) << e;
}

TEST(TractogramTrx, MalformedJsonSaysWhere)
{
  for (const char* text : { "{\"NB_STREAMLINES\": 3, \"NB_VERTICES\": 6,}",
         "{\"NB_STREAMLINES\": NaN, \"NB_VERTICES\": 6}", "{\"NB_STREAMLINES\": 3, \"NB_VERTICES",
         "{\"NB_STREAMLINES\": 3, \"NB_STREAMLINES\": 3, \"NB_VERTICES\": 6}", "[3, 6]", "",
         "{\"NB_STREAMLINES\": 03, \"NB_VERTICES\": 6}", "{\"a\": [[[[[[[[[[[[[[[[[[[[[[[[[[[[["
         "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]"
         "]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]}" })
  {
    const std::string e = ErrorWith("header.json", Text(text));
    EXPECT_EQ(e.rfind("t.trx: header.json", 0), 0u) << text << " -> " << e;
  }
  const std::string e = ErrorWith("header.json", Text("{\"NB_STREAMLINES\": 3,, }"));
  EXPECT_NE(e.find("at byte 21: expected a string key"), std::string::npos) << e;
}

TEST(TractogramTrx, WriterRefusesWhatTrxCannotHold)
{
  dti::Tractogram t = EveryType(dti::TractValueType::Float32);
  std::string error;
  t.pointData[0].name = "a.b";
  EXPECT_FALSE(dti::WriteTrx(TempPath("bad.trx"), t, error));
  EXPECT_NE(error.find("'a.b' has '.'"), std::string::npos) << error;
  t.pointData[0].name = "u8";
  EXPECT_FALSE(dti::WriteTrx(TempPath("bad.trx"), t, error));
  EXPECT_NE(error.find("'u8' is used twice"), std::string::npos) << error;
  struct stat info;
  EXPECT_NE(::stat(TempPath("bad.trx").c_str(), &info), 0); // nothing left under the name
  EXPECT_NE(::stat(TempPath("bad.trx.partial").c_str(), &info), 0);
  EXPECT_FALSE(dti::WriteTrx("/nonexistent-dir/x.trx", EveryType(dti::TractValueType::Float32), error));
  EXPECT_NE(error.find("/nonexistent-dir/x.trx"), std::string::npos) << error;
}
