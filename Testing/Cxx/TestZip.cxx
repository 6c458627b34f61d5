// TestZip.cxx: the zip container of .trx (DTIZip.h): the writer read back, ZIP64 end records
// (more than 65535 entries), ZIP64 extra fields written by hand, the inflate size bound, and
// overlapping entries.
#include "DTIZip.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>
#include <vector>

namespace
{
using Bytes = std::vector<unsigned char>;

Bytes ReadFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void Put(Bytes& b, std::uint64_t v, int n)
{
  for (int i = 0; i < n; ++i)
    b.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
} // namespace

TEST(Zip, WriterReadBackWithCrcAndZip64EndRecord)
{
  const std::string path = "/tmp/dtizip-test-" + std::to_string(::getpid()) + ".zip";
  std::string error;
  const std::size_t count = 70000; // > 65535: needs the ZIP64 end record
  {
    dti::zip::Writer w;
    ASSERT_TRUE(w.Open(path, error)) << error;
    for (std::size_t i = 0; i < count; ++i)
    {
      const std::string data(i % 7, static_cast<char>('a' + i % 26));
      ASSERT_TRUE(w.Begin("e" + std::to_string(i), data.size(), error) &&
        w.Write(data.data(), data.size(), error) && w.End(error))
        << error;
    }
    ASSERT_TRUE(w.Finish(error)) << error;
  }
  const Bytes zip = ReadFile(path);
  std::remove(path.c_str());
  std::vector<dti::zip::Entry> entries;
  ASSERT_TRUE(dti::zip::ReadDirectory(zip.data(), zip.size(), "z", entries, error)) << error;
  ASSERT_EQ(entries.size(), count);
  for (std::size_t i = 0; i < count; i += 997)
  {
    const std::string data(i % 7, static_cast<char>('a' + i % 26));
    EXPECT_EQ(entries[i].name, "e" + std::to_string(i));
    EXPECT_EQ(entries[i].method, 0);
    ASSERT_EQ(entries[i].size, data.size());
    EXPECT_EQ(std::memcmp(zip.data() + entries[i].dataOffset, data.data(), data.size()), 0);
    EXPECT_EQ(entries[i].crc, crc32(0, reinterpret_cast<const Bytef*>(data.data()), data.size()));
  }
  // A count that the entries cannot hold is refused before anything is reserved for it.
  Bytes lie = zip;
  const std::size_t end = lie.size() - 22;
  ASSERT_EQ(std::memcmp(&lie[end], "PK\5\6", 4), 0);
  const std::size_t record = end - 20 - 56;
  ASSERT_EQ(std::memcmp(&lie[record], "PK\6\6", 4), 0);
  for (int i = 0; i < 8; ++i)
    lie[record + 24 + i] = lie[record + 32 + i] = i == 4 ? 1 : 0; // 2^32 entries
  EXPECT_FALSE(dti::zip::ReadDirectory(lie.data(), lie.size(), "z", entries, error));
  EXPECT_NE(error.find("claims 4294967296 entries"), std::string::npos) << error;
}

TEST(Zip, Zip64ExtraFieldsAndOverlap)
{
  // One stored entry whose central header has 0xFFFFFFFF sizes and offset, the real values in
  // its ZIP64 extra field.
  const std::string name = "positions.3.float32", data = "0123456789ab";
  Bytes zip;
  Put(zip, 0x04034b50, 4), Put(zip, 45, 2), Put(zip, 0, 2), Put(zip, 0, 2), Put(zip, 0, 4);
  const std::uint32_t crc = crc32(0, reinterpret_cast<const Bytef*>(data.data()), data.size());
  Put(zip, crc, 4), Put(zip, data.size(), 4), Put(zip, data.size(), 4), Put(zip, name.size(), 2);
  Put(zip, 0, 2);
  zip.insert(zip.end(), name.begin(), name.end());
  zip.insert(zip.end(), data.begin(), data.end());
  const std::size_t central = zip.size();
  auto centralHeader = [&](Bytes& z) {
    Put(z, 0x02014b50, 4), Put(z, 45, 2), Put(z, 45, 2), Put(z, 0, 2), Put(z, 0, 2), Put(z, 0, 4);
    Put(z, crc, 4), Put(z, 0xFFFFFFFF, 4), Put(z, 0xFFFFFFFF, 4), Put(z, name.size(), 2);
    Put(z, 28, 2), Put(z, 0, 2), Put(z, 0, 2), Put(z, 0, 2), Put(z, 0, 4), Put(z, 0xFFFFFFFF, 4);
    z.insert(z.end(), name.begin(), name.end());
    Put(z, 1, 2), Put(z, 24, 2), Put(z, data.size(), 8), Put(z, data.size(), 8), Put(z, 0, 8);
  };
  auto finish = [&](Bytes z, int entries) {
    const std::size_t size = z.size() - central;
    Put(z, 0x06054b50, 4), Put(z, 0, 4), Put(z, entries, 2), Put(z, entries, 2), Put(z, size, 4);
    Put(z, central, 4), Put(z, 0, 2);
    return z;
  };
  Bytes one = zip;
  centralHeader(one);
  one = finish(one, 1);
  std::vector<dti::zip::Entry> entries;
  std::string error;
  ASSERT_TRUE(dti::zip::ReadDirectory(one.data(), one.size(), "z", entries, error)) << error;
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].size, data.size());
  EXPECT_EQ(entries[0].dataOffset, 30 + name.size());
  // The same entry listed twice: the bytes would be read twice, and a small file could make a
  // large output that way.
  Bytes two = zip;
  centralHeader(two);
  centralHeader(two);
  two = finish(two, 2);
  EXPECT_FALSE(dti::zip::ReadDirectory(two.data(), two.size(), "z", entries, error));
  EXPECT_NE(error.find("overlap"), std::string::npos) << error;
}

TEST(Zip, InflateIsBoundedByDeflatesLargestRatio)
{
  const Bytes zeros(1 << 20, 0);
  Bytes packed(compressBound(zeros.size()));
  z_stream z{};
  ASSERT_EQ(deflateInit2(&z, 9, Z_DEFLATED, -MAX_WBITS, 9, Z_DEFAULT_STRATEGY), Z_OK);
  z.next_in = const_cast<Bytef*>(zeros.data());
  z.avail_in = zeros.size();
  z.next_out = packed.data();
  z.avail_out = packed.size();
  ASSERT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  packed.resize(z.total_out);
  deflateEnd(&z);
  dti::zip::Entry entry;
  entry.name = "dpv/zeros.uint8";
  entry.method = 8;
  entry.compressedSize = packed.size();
  entry.size = zeros.size();
  entry.crc = crc32(0, zeros.data(), zeros.size());
  dti::Column<unsigned char> out;
  std::string error;
  ASSERT_TRUE(dti::zip::Inflate(packed.data(), entry, "z", out, error)) << error;
  ASSERT_EQ(out.Size(), zeros.size());
  EXPECT_EQ(std::memcmp(out.Data(), zeros.data(), zeros.size()), 0);
  // 1 MiB of zeros deflates to ~1 KiB, under the 1032:1 bound; 1032x more cannot be real.
  entry.size = entry.compressedSize * 1032 + 1025;
  EXPECT_FALSE(dti::zip::Inflate(packed.data(), entry, "z", out, error));
  EXPECT_NE(error.find("more than deflate can produce"), std::string::npos) << error;
  entry.size = zeros.size() - 1; // the stream goes on past the declared size
  EXPECT_FALSE(dti::zip::Inflate(packed.data(), entry, "z", out, error));
  EXPECT_NE(error.find("more than its declared"), std::string::npos) << error;
  entry.size = zeros.size() + 1;
  EXPECT_FALSE(dti::zip::Inflate(packed.data(), entry, "z", out, error));
  EXPECT_NE(error.find("ends early"), std::string::npos) << error;
  // A truncated stream (of data that does not compress, so the ratio bound is not what stops it).
  Bytes noise(4096);
  std::uint32_t state = 12345;
  for (auto& b : noise)
    b = static_cast<unsigned char>((state = state * 1664525u + 1013904223u) >> 24);
  uLongf length = compressBound(noise.size());
  Bytes wrapped(length);
  ASSERT_EQ(compress2(wrapped.data(), &length, noise.data(), noise.size(), 9), Z_OK);
  entry.size = noise.size();
  entry.crc = crc32(0, noise.data(), noise.size());
  entry.compressedSize = (length - 6) / 2; // the raw stream between zlib's 2-byte head and tail
  EXPECT_FALSE(dti::zip::Inflate(wrapped.data() + 2, entry, "z", out, error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
}
