// TestTractogramTrk.cxx: TrackVis .trk in the core (DTITrk.cxx): nibabel's voxmm -> RAS affine
// (half-voxel shift, voxel_order reorientation, vox_to_ras) checked against hand-composed
// values, both byte orders, scalars and properties with nibabel's encoded widths, zero-vertex
// streamlines, what we write parsed back, and every bad input with its error.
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
// A .trk being built: header fields by byte offset, then streamline records, in either order.
struct TrkFile
{
  bool big = false;
  std::vector<unsigned char> bytes = std::vector<unsigned char>(1000, 0);

  TrkFile(bool bigEndian = false) : big(bigEndian)
  {
    std::memcpy(bytes.data(), "TRACK", 5);
    Int32(996, 1000);
    Int32(992, 2);
    for (int i = 0; i < 3; ++i)
    {
      Int16(6 + 2 * i, 10);
      Float(12 + 4 * i, 1.0f);
    }
    for (int i = 0; i < 4; ++i)
      Float(440 + 4 * (5 * i), 1.0f); // identity vox_to_ras
    std::memcpy(bytes.data() + 948, "RAS", 3);
  }
  void Put(std::size_t at, const void* v, int n)
  {
    unsigned char b[4];
    std::memcpy(b, v, n);
    if (big)
      for (int i = 0; i < n / 2; ++i)
        std::swap(b[i], b[n - 1 - i]);
    if (at + n > bytes.size())
      bytes.resize(at + n);
    std::memcpy(bytes.data() + at, b, n);
  }
  void Int16(std::size_t at, std::int16_t v) { Put(at, &v, 2); }
  void Int32(std::size_t at, std::int32_t v) { Put(at, &v, 4); }
  void Float(std::size_t at, float v) { Put(at, &v, 4); }
  void Matrix(const double m[16])
  {
    for (int i = 0; i < 16; ++i)
      Float(440 + 4 * i, static_cast<float>(m[i]));
  }
  void Name(std::size_t at, const char* text, std::size_t n)
  {
    std::memcpy(bytes.data() + at, text, n);
  }
  /// One record: n, the points with their scalars, the properties.
  void Line(const std::vector<float>& values, std::int32_t n, const std::vector<float>& props = {})
  {
    Int32(bytes.size(), n);
    for (float v : values)
      Float(bytes.size(), v);
    for (float v : props)
      Float(bytes.size(), v);
  }
};

bool Parse(const std::vector<unsigned char>& bytes, dti::Tractogram& t, std::string& error,
  std::vector<std::string>* warnings = nullptr)
{
  dti::TractReadOptions options;
  options.warnings = warnings;
  return dti::ParseTrk(bytes.data(), bytes.size(), "x.trk", t, error, options);
}

std::vector<float> Points(const dti::Tractogram& t)
{
  return std::vector<float>(t.positions.As<float>(), t.positions.As<float>() + 3 * t.Vertices());
}

std::string ErrorOf(const std::vector<unsigned char>& bytes)
{
  dti::Tractogram t;
  std::string error;
  EXPECT_FALSE(Parse(bytes, t, error));
  EXPECT_EQ(t.Streamlines(), 0u);
  EXPECT_NE(error.find("x.trk"), std::string::npos) << error;
  return error;
}
} // namespace

TEST(TractogramTrk, IdentityRasIsTheHalfVoxelShift)
{
  // nibabel's default header: 1 mm, RAS, identity vox_to_ras: RAS = voxmm - 0.5.
  TrkFile f;
  f.Line({ 0.5f, 1.5f, 2.75f, 10, 20, 30 }, 2);
  f.Line({}, 0); // zero-vertex streamline
  f.Line({ 100.25f, 0.5f, 7 }, 1);
  dti::Tractogram t;
  std::string error;
  ASSERT_TRUE(Parse(f.bytes, t, error)) << error;
  EXPECT_EQ(Points(t), (std::vector<float>{ 0, 1, 2.25f, 9.5f, 19.5f, 29.5f, 99.75f, 0, 6.5f }));
  ASSERT_EQ(t.offsets.Size(), 4u);
  EXPECT_EQ(t.offsets[1], 2u);
  EXPECT_EQ(t.offsets[2], 2u);
  EXPECT_EQ(t.offsets[3], 3u);
  EXPECT_TRUE(t.reference.valid);
  EXPECT_EQ(t.reference.voxelOrder, "RAS");
}

TEST(TractogramTrk, LpsVoxelOrderAgainstARasAffine)
{
  // voxel_order LPS, vox_to_ras RAS (2 mm, translated): x and y flip around the grid,
  // RAS = V2R . [(d-1) - i, (d-1) - j, k] with i = voxmm / vs - 0.5 (nibabel's composition).
  TrkFile f;
  const int dims[3] = { 10, 20, 30 };
  for (int i = 0; i < 3; ++i)
  {
    f.Int16(6 + 2 * i, static_cast<std::int16_t>(dims[i]));
    f.Float(12 + 4 * i, 2.0f);
  }
  const double v2r[16] = { 2, 0, 0, -10, 0, 2, 0, 20.5, 0, 0, 2, -30, 0, 0, 0, 1 };
  f.Matrix(v2r);
  f.Name(948, "LPS", 3);
  const float p[3] = { 3.3f, 7.7f, 11.1f };
  f.Line({ p[0], p[1], p[2] }, 1);
  dti::Tractogram t;
  std::string error;
  ASSERT_TRUE(Parse(f.bytes, t, error)) << error;
  const double i = (dims[0] - 1) - (p[0] / 2.0 - 0.5), j = (dims[1] - 1) - (p[1] / 2.0 - 0.5),
               k = p[2] / 2.0 - 0.5;
  const std::vector<float> expected = { static_cast<float>(2 * i - 10),
    static_cast<float>(2 * j + 20.5), static_cast<float>(2 * k - 30) };
  EXPECT_EQ(Points(t), expected);
}

TEST(TractogramTrk, PermutedAndFlippedVoxToRas)
{
  // vox_to_ras maps voxel i to -y, j to z, k to x (axis codes P S R); voxel_order "PSR" matches
  // them (no reorientation): RAS = V2R . (voxmm / vs - 0.5).
  TrkFile f;
  const double v2r[16] = { 0, 0, 3, 1, -1, 0, 0, 2, 0, 2, 0, 3, 0, 0, 0, 1 };
  f.Matrix(v2r);
  f.Float(12, 1), f.Float(16, 2), f.Float(20, 3);
  f.Name(948, "PSR", 3);
  f.Line({ 4, 6, 9 }, 1);
  dti::Tractogram t;
  std::string error;
  ASSERT_TRUE(Parse(f.bytes, t, error)) << error;
  const double v[3] = { 4 / 1.0 - 0.5, 6 / 2.0 - 0.5, 9 / 3.0 - 0.5 };
  EXPECT_EQ(Points(t), (std::vector<float>{ static_cast<float>(3 * v[2] + 1),
                         static_cast<float>(-v[0] + 2), static_cast<float>(2 * v[1] + 3) }));
}

TEST(TractogramTrk, BigEndianHeaderAndBody)
{
  for (bool big : { false, true })
  {
    TrkFile f(big);
    f.Int16(36, 4);                           // n_scalars: "rgb" x3 + one unnamed
    f.Name(38, "rgb\0" "3", 5);               // nibabel's encode_value_in_name
    f.Int16(238, 2);                          // n_properties
    f.Name(240, "len", 3);
    f.Int32(988, 1);                          // n_count
    f.Line({ 1, 2, 3, 10, 11, 12, 13 }, 1, { 5, 6 });
    dti::Tractogram t;
    std::string error;
    ASSERT_TRUE(Parse(f.bytes, t, error)) << error;
    EXPECT_EQ(Points(t), (std::vector<float>{ 0.5f, 1.5f, 2.5f }));
    ASSERT_EQ(t.pointData.size(), 2u);
    EXPECT_EQ(t.pointData[0].name, "rgb");
    EXPECT_EQ(t.pointData[0].components, 3);
    EXPECT_EQ(t.pointData[0].As<float>()[2], 12);
    EXPECT_EQ(t.pointData[1].name, "scalars");
    EXPECT_EQ(t.pointData[1].As<float>()[0], 13);
    ASSERT_EQ(t.cellData.size(), 2u);
    EXPECT_EQ(t.cellData[0].name, "len");
    EXPECT_EQ(t.cellData[1].name, "properties");
    EXPECT_EQ(t.cellData[1].As<float>()[0], 6);
    bool sawEndianness = false;
    for (const auto& e : t.header)
      if (e.key == "endianness")
      {
        sawEndianness = true;
        EXPECT_EQ(e.text, big ? "big" : "little");
      }
    EXPECT_TRUE(sawEndianness);
  }
}

TEST(TractogramTrk, EmptyVoxelOrderIsLpsAndUnsetMatrixIsDerived)
{
  TrkFile f;
  std::memset(f.bytes.data() + 948, 0, 4);
  const double zero[16] = {};
  f.Matrix(zero);
  f.Line({ 0.5f, 0.5f, 0.5f }, 1);
  dti::Tractogram t;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(Parse(f.bytes, t, error, &warnings)) << error;
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("LPS assumed"), std::string::npos);
  EXPECT_NE(warnings[1].find("not recorded"), std::string::npos);
  // LPS order, derived RAS matrix (1 mm): x and y flip around the 10-voxel grid.
  EXPECT_EQ(Points(t), (std::vector<float>{ 9, 9, 0 }));
  EXPECT_EQ(t.reference.voxelOrder, "LPS");
}

TEST(TractogramTrk, WhatWeWriteWeRead)
{
  dti::Tractogram t;
  t.positions.components = 3;
  const std::vector<float> points = { 10.25f, -3.5f, 4, 11, -2.75f, 4.5f, 0.125f, 8, 9 };
  t.positions.bytes.ReserveExactly(36);
  std::memcpy(t.positions.bytes.Data(), points.data(), 36);
  t.positions.bytes.Resize(36);
  for (std::uint64_t o : { 0, 2, 2, 3 })
    t.offsets.Push(o);
  dti::TractArray fa, len;
  fa.name = "fa", len.name = "length", len.components = 2;
  fa.bytes.ReserveExactly(12), len.bytes.ReserveExactly(24);
  const float faValues[3] = { 0.5f, 0.25f, 1 }, lenValues[6] = { 1, 2, 3, 4, 5, 6 };
  std::memcpy(fa.bytes.Data(), faValues, 12), fa.bytes.Resize(12);
  std::memcpy(len.bytes.Data(), lenValues, 24), len.bytes.Resize(24);
  t.pointData.push_back(std::move(fa));
  t.cellData.push_back(std::move(len));
  t.reference.valid = true;
  t.reference.dimensions = { 20, 30, 40 };
  t.reference.voxelSize = { 2, 2, 2 };
  t.reference.voxelToRas = { 2, 0, 0, -20, 0, 2, 0, -30, 0, 0, 2, -40, 0, 0, 0, 1 };
  t.reference.voxelOrder = "LAS";
  const std::string path = testing::TempDir() + "dti_trk_roundtrip.trk";
  std::string error;
  ASSERT_TRUE(dti::WriteTrk(path, t, error)) << error;
  dti::Tractogram back;
  ASSERT_TRUE(dti::ReadTrk(path, back, error)) << error;
  // Axis-aligned, power-of-two voxels: the arithmetic is exact both ways.
  EXPECT_EQ(Points(back), points);
  ASSERT_EQ(back.Streamlines(), 3u);
  EXPECT_EQ(back.offsets[1], 2u);
  EXPECT_EQ(back.offsets[2], 2u);
  ASSERT_EQ(back.pointData.size(), 1u);
  EXPECT_EQ(back.pointData[0].name, "fa");
  EXPECT_EQ(back.pointData[0].As<float>()[2], 1);
  ASSERT_EQ(back.cellData.size(), 1u);
  EXPECT_EQ(back.cellData[0].name, "length");
  EXPECT_EQ(back.cellData[0].components, 2);
  EXPECT_EQ(back.cellData[0].As<float>()[5], 6);
  EXPECT_EQ(back.reference.voxelOrder, "LAS");
  EXPECT_EQ(back.reference.dimensions, t.reference.dimensions);
  std::remove(path.c_str());

  t.reference.valid = false;
  EXPECT_FALSE(dti::WriteTrk(path, t, error));
  EXPECT_NE(error.find("no reference geometry"), std::string::npos) << error;
  t.reference.valid = true;
  t.pointData[0].name = "a name of more than 20 bytes";
  EXPECT_FALSE(dti::WriteTrk(path, t, error));
  EXPECT_NE(error.find("does not fit the 20 bytes"), std::string::npos) << error;
  t.pointData[0].name = "fa";
  t.pointData[0].type = dti::TractValueType::Float64;
  EXPECT_FALSE(dti::WriteTrk(path, t, error));
  EXPECT_NE(error.find("not float32"), std::string::npos) << error;
  std::remove(path.c_str());
}

TEST(TractogramTrk, BadInputsSayWhatIsWrong)
{
  auto expect = [](const std::vector<unsigned char>& bytes, const char* words) {
    const std::string error = ErrorOf(bytes);
    EXPECT_NE(error.find(words), std::string::npos) << error;
  };
  TrkFile ok;
  ok.Line({ 1, 2, 3, 4, 5, 6 }, 2);
  expect(std::vector<unsigned char>(ok.bytes.begin(), ok.bytes.begin() + 999), "shorter than");
  {
    TrkFile f = ok;
    f.bytes[0] = 'X';
    expect(f.bytes, "not a TrackVis");
  }
  {
    TrkFile f = ok;
    f.Int32(996, 999);
    expect(f.bytes, "hdr_size is 999");
  }
  {
    TrkFile f = ok;
    f.Int32(992, 7);
    expect(f.bytes, "version 7");
  }
  {
    TrkFile f = ok; // truncated in the middle of a streamline
    f.bytes.resize(f.bytes.size() - 4);
    expect(f.bytes, "claims 2 points, past the end of the file");
  }
  {
    TrkFile f; // a NaN in the middle
    f.Line({ 1, 2, 3, 4, std::numeric_limits<float>::quiet_NaN(), 6, 7, 8, 9 }, 3);
    expect(f.bytes, "point 1 has a NaN or Inf coordinate");
  }
  {
    TrkFile f = ok;
    f.Int32(988, 1000000000); // absurd n_count
    expect(f.bytes, "n_count claims 1000000000 streamlines");
  }
  {
    TrkFile f;
    f.Line({}, 2147483647); // absurd point count
    expect(f.bytes, "claims 2147483647 points, past the end");
  }
  {
    TrkFile f;
    f.Line({}, -5);
    expect(f.bytes, "a negative count");
  }
  {
    TrkFile f = ok;
    f.bytes.push_back(0), f.bytes.push_back(0);
    expect(f.bytes, "2 stray bytes");
  }
  {
    TrkFile f = ok;
    f.Int16(36, -1);
    expect(f.bytes, "negative n_scalars");
  }
  {
    TrkFile f = ok;
    f.Float(16, 0);
    expect(f.bytes, "voxel size 0.000000 is not a positive number");
  }
  {
    TrkFile f = ok;
    const double singular[16] = { 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    f.Matrix(singular);
    expect(f.bytes, "no direction");
  }
  {
    TrkFile f = ok;
    f.Float(440, std::numeric_limits<float>::quiet_NaN());
    expect(f.bytes, "vox_to_ras has NaN");
  }
  {
    TrkFile f; // finite voxmm that 1e-30 mm voxels scale past the float range
    for (int i = 0; i < 3; ++i)
      f.Float(12 + 4 * i, 1e-30f);
    f.Line({ 1e10f, 1, 1 }, 1);
    expect(f.bytes, "leaves the float range in RAS");
  }
  {
    TrkFile f = ok;
    f.Name(948, "RRS", 3);
    expect(f.bytes, "voxel_order 'RRS'");
  }
  {
    TrkFile f = ok;
    f.Int16(36, 1);
    f.Name(38, "fa\0x", 4);
    expect(f.bytes, "followed by bytes other than a width");
  }
}

TEST(TractogramTrk, ExtraBytesAfterNCountAreAWarning)
{
  TrkFile f;
  f.Int32(988, 1);
  f.Line({ 1, 2, 3 }, 1);
  f.Line({ 1, 2, 3 }, 1);
  dti::Tractogram t;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(Parse(f.bytes, t, error, &warnings)) << error;
  EXPECT_EQ(t.Streamlines(), 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("16 bytes after"), std::string::npos) << warnings[0];
}
