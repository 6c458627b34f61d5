// DTINiftiImage.cxx: dti::nifti::Image, the values of a NIfTI file (DTINifti.h): a .nii mapped
// from the page cache, a .nii.gz inflated into a block no larger than its stream justifies.
#include "DTINifti.h"

#include "DTIMappedFile.h"
#include "DTIMemory.h"
#include "DTINiftiBytes.h"

#include <zlib.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>

namespace dti
{
namespace nifti
{
using bytes::kHeaderBytes;
using bytes::Load;
using bytes::Number;

namespace
{
bool IsGzip(const std::string& path)
{
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
    return false;
  unsigned char magic[2] = { 0, 0 };
  const bool gz = std::fread(magic, 1, 2, f) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  std::fclose(f);
  return gz;
}

// Why `path` cannot be opened ("it does not exist", ...), empty when it is a readable file.
std::string Unreadable(const std::string& path, std::uint64_t& size)
{
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    return "it does not exist";
  if (S_ISDIR(st.st_mode))
    return "it is a directory, expected a file";
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
    return "it is not readable (no read permission)";
  std::fclose(f);
  size = static_cast<std::uint64_t>(st.st_size);
  return std::string();
}

// gzread in pieces of at most 1 GiB (its count is an unsigned int); the bytes it gave.
std::uint64_t GzRead(gzFile gz, unsigned char* to, std::uint64_t n, std::string& error)
{
  std::uint64_t done = 0;
  while (done < n)
  {
    const unsigned int piece =
      static_cast<unsigned int>(std::min<std::uint64_t>(n - done, 1u << 30));
    const int got = gzread(gz, to + done, piece);
    if (got < 0)
    {
      int code = 0;
      error = std::string("the gzip stream is corrupt (") + gzerror(gz, &code) + ")";
      return done;
    }
    if (got == 0)
      break;
    done += static_cast<std::uint64_t>(got);
  }
  return done;
}

struct GzCloser
{
  void operator()(gzFile_s* gz) const
  {
    if (gz)
      gzclose(gz);
  }
};
using GzPtr = std::unique_ptr<gzFile_s, GzCloser>;
} // namespace

Image::~Image()
{
  this->Release();
}

void Image::Release()
{
  if (this->OwnerIsMapping)
    delete static_cast<MappedFile*>(this->Owner);
  else
    FreeMemory(this->Owner);
  this->Owner = nullptr;
  this->Values = nullptr;
  this->OwnerIsMapping = false;
}

bool Image::OpenHeader(const std::string& path, std::string& error)
{
  this->Release();
  const std::string why = Unreadable(path, this->DiskSize);
  if (!why.empty())
  {
    error = why;
    return false;
  }
  this->Compressed = IsGzip(path);
  unsigned char bytes[kHeaderBytes];
  std::size_t got = 0;
  if (this->Compressed)
  {
    GzPtr gz(gzopen(path.c_str(), "rb"));
    if (!gz)
    {
      error = "it cannot be opened as gzip";
      return false;
    }
    got = static_cast<std::size_t>(GzRead(gz.get(), bytes, kHeaderBytes, error));
    if (!error.empty())
      return false;
  }
  else
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    got = f ? std::fread(bytes, 1, kHeaderBytes, f) : 0;
    if (f)
      std::fclose(f);
  }
  if (!ParseHeader(bytes, got, this->Info, error) ||
    !CountValues(this->Info, this->VoxelCount, this->PerVoxel, error))
  {
    return false;
  }
  this->Bytes = BytesPerValue(this->Info.datatype);
  const double slope = this->Info.sclSlope;
  // nifti1.h: a slope of 0 means no scaling; a NaN slope (nibabel writes it) too.
  this->Scaled = std::isfinite(slope) && slope != 0 &&
    (slope != 1 || (std::isfinite(this->Info.sclInter) && this->Info.sclInter != 0));
  this->ScaleSlope = this->Scaled ? slope : 1;
  this->ScaleInter = this->Scaled && std::isfinite(this->Info.sclInter) ? this->Info.sclInter : 0;
  if (!this->Compressed)
  {
    const double needed = this->Info.voxOffset + static_cast<double>(this->ValueBytes());
    if (static_cast<double>(this->DiskSize) < needed)
    {
      error = "it is truncated: " + std::to_string(this->DiskSize) + " bytes, but vox_offset " +
        Number(this->Info.voxOffset) + " + " + std::to_string(this->ValueBytes()) +
        " bytes of values (dim and datatype) need " + Number(needed);
      return false;
    }
  }
  return true;
}

namespace
{
// Skips the `offset` bytes of header and extensions, then reads at most `total` bytes into a
// block that grows with what arrives (doubling from 16 MiB): a header that claims more than the
// stream holds costs at most twice what it holds. Returns the block (null when memory ran out
// or nothing came); `skipped` and `have` count the bytes passed and read, `error` a zlib error.
unsigned char* Inflate(gzFile gz, std::uint64_t offset, std::uint64_t total, std::uint64_t& skipped,
  std::uint64_t& have, std::string& error, const std::function<void(double)>& progress)
{
  unsigned char skip[4096];
  skipped = have = 0;
  while (skipped < offset && error.empty())
  {
    const std::uint64_t n =
      GzRead(gz, skip, std::min<std::uint64_t>(sizeof skip, offset - skipped), error);
    if (n == 0)
      break;
    skipped += n;
  }
  std::uint64_t capacity = 0;
  unsigned char* block = nullptr;
  while (skipped == offset && have < total && error.empty())
  {
    if (have == capacity)
    {
      const std::uint64_t grown =
        std::min<std::uint64_t>(total, std::max<std::uint64_t>(capacity * 2, 1 << 24));
      void* moved = GrowMemory(block, static_cast<std::size_t>(grown));
      if (!moved)
      {
        FreeMemory(block);
        error = "there is not enough memory for its " + std::to_string(total) + " value bytes";
        return nullptr;
      }
      block = static_cast<unsigned char*>(moved);
      capacity = grown;
    }
    const std::uint64_t piece = std::min<std::uint64_t>(capacity - have, 1 << 23);
    const std::uint64_t n = GzRead(gz, block + have, piece, error);
    if (n == 0)
      break;
    have += n;
    if (progress)
      progress(static_cast<double>(have) / static_cast<double>(total));
  }
  return block;
}
} // namespace

bool Image::MapValues(const std::string& path, std::string& error)
{
  const std::uint64_t total = this->ValueBytes();
  const std::uint64_t offset = static_cast<std::uint64_t>(this->Info.voxOffset);
  auto mapped = std::make_unique<MappedFile>();
  if (!mapped->Open(path, error))
    return false;
  if (mapped->Size() < offset + total)
  {
    error = "it is truncated: " + std::to_string(mapped->Size()) + " bytes, expected " +
      std::to_string(offset + total);
    return false;
  }
  this->Values = mapped->Data() + offset;
  this->Owner = mapped.release();
  this->OwnerIsMapping = true;
  return true;
}

bool Image::InflateValues(const std::string& path, double maxBytes, std::string& error)
{
  const std::uint64_t total = this->ValueBytes();
  const std::uint64_t offset = static_cast<std::uint64_t>(this->Info.voxOffset);
  if (static_cast<double>(total) > maxBytes)
  {
    error = "its values need " + std::to_string(total) +
      " bytes once decompressed, more than the " + Number(maxBytes) + " that are available";
    return false;
  }
  GzPtr gz(gzopen(path.c_str(), "rb"));
  if (!gz)
  {
    error = "it cannot be opened as gzip";
    return false;
  }
  gzbuffer(gz.get(), 1 << 17);
  std::uint64_t skipped = 0, have = 0;
  unsigned char* block = Inflate(gz.get(), offset, total, skipped, have, error, this->Progress);
  unsigned char extra = 0;
  const bool longer = error.empty() && have == total && GzRead(gz.get(), &extra, 1, error) > 0;
  if (!error.empty() || skipped + have != offset + total || longer)
  {
    FreeMemory(block);
    if (!error.empty())
      error = "it is truncated or corrupt: " + error;
    else if (longer)
      error = "its decompressed stream is longer than vox_offset + the " + std::to_string(total) +
        " value bytes that dim and datatype give: the header is wrong";
    else
      error = "it is truncated: the decompressed stream ends after " +
        std::to_string(skipped + have) +
        " bytes, expected vox_offset + values = " + std::to_string(offset + total);
    return false;
  }
  this->Values = block;
  this->Owner = block;
  this->OwnerIsMapping = false;
  return true;
}

bool Image::ReadValues(const std::string& path, double maxBytes, std::string& error)
{
  error.clear(); // the reads stop at the first error they record
  if (!this->OpenHeader(path, error))
    return false;
  return this->Compressed ? this->InflateValues(path, maxBytes, error)
                          : this->MapValues(path, error);
}

double Image::Raw(std::uint64_t voxel, std::uint64_t component) const
{
  const unsigned char* p =
    this->Values + (component * this->VoxelCount + voxel) * static_cast<std::uint64_t>(this->Bytes);
  const bool s = this->Info.swapped;
  switch (this->Info.datatype)
  {
    case UInt8:
      return p[0];
    case Int8:
      return static_cast<signed char>(p[0]);
    case Int16:
      return Load<std::int16_t>(p, s);
    case UInt16:
      return Load<std::uint16_t>(p, s);
    case Int32:
      return Load<std::int32_t>(p, s);
    case UInt32:
      return Load<std::uint32_t>(p, s);
    case Int64:
      return static_cast<double>(Load<std::int64_t>(p, s));
    case UInt64:
      return static_cast<double>(Load<std::uint64_t>(p, s));
    case Float32:
      return Load<float>(p, s);
    default:
      return Load<double>(p, s);
  }
}
} // namespace nifti
} // namespace dti
