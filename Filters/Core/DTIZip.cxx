// DTIZip.cxx: see DTIZip.h. Record layouts: PKWARE APPNOTE.TXT 6.3 (sections 4.3.7 local
// header, 4.3.12 central directory header, 4.3.14-16 end records, 4.5.3 ZIP64 extra field).
#include "DTIZip.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <numeric>

namespace dti
{
namespace zip
{
namespace
{
constexpr std::uint32_t LocalSignature = 0x04034b50;
constexpr std::uint32_t CentralSignature = 0x02014b50;
constexpr std::uint32_t EndSignature = 0x06054b50;
constexpr std::uint32_t End64Signature = 0x06064b50;
constexpr std::uint32_t Locator64Signature = 0x07064b50;
constexpr std::size_t LocalSize = 30, CentralSize = 46, EndSize = 22, End64Size = 56,
                      Locator64Size = 20;
constexpr std::uint32_t Max32 = 0xFFFFFFFFu;
/// Deflate's largest expansion: a 258-byte match costs at least 2 bits (RFC 1951), so no more
/// than 1032 bytes come out of one byte of input; the constant covers a stream's end block.
constexpr std::uint64_t MaxDeflateRatio = 1032, DeflateSlack = 1024;

std::uint16_t U16(const unsigned char* p)
{
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t U32(const unsigned char* p)
{
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
    (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint64_t U64(const unsigned char* p)
{
  return static_cast<std::uint64_t>(U32(p)) | (static_cast<std::uint64_t>(U32(p + 4)) << 32);
}
void Put16(unsigned char* p, std::uint64_t v)
{
  p[0] = static_cast<unsigned char>(v);
  p[1] = static_cast<unsigned char>(v >> 8);
}
void Put32(unsigned char* p, std::uint64_t v)
{
  Put16(p, v);
  Put16(p + 2, v >> 16);
}
void Put64(unsigned char* p, std::uint64_t v)
{
  Put32(p, v);
  Put32(p + 4, v >> 32);
}

struct EndRecord
{
  std::uint64_t entries = 0, directorySize = 0, directoryOffset = 0;
};

// The end of central directory record (and the ZIP64 one it points to, when it does).
bool FindEnd(const unsigned char* data, std::size_t size, const std::string& name,
  EndRecord& end, std::string& error)
{
  if (size < EndSize)
  {
    error = name + ": not a zip file (" + std::to_string(size) +
      " bytes, shorter than a zip's 22-byte end record)";
    return false;
  }
  // The record is the last 22 bytes plus a comment of at most 65535 bytes; search backwards.
  const std::size_t lowest = size > EndSize + 0xFFFF ? size - EndSize - 0xFFFF : 0;
  std::size_t at = size - EndSize;
  for (;; --at)
  {
    if (U32(data + at) == EndSignature && at + EndSize + U16(data + at + 20) == size)
      break;
    if (at == lowest)
    {
      error = name + ": not a zip file, or truncated (no end of central directory record in "
                     "its last 64 KiB)";
      return false;
    }
  }
  const unsigned char* e = data + at;
  if (U16(e + 4) != 0 || U16(e + 6) != 0 || U16(e + 8) != U16(e + 10))
  {
    error = name + ": a zip split over several disks, which is not supported";
    return false;
  }
  end.entries = U16(e + 10);
  end.directorySize = U32(e + 12);
  end.directoryOffset = U32(e + 16);
  std::uint64_t directoryEnd = at;
  const bool wants64 =
    end.entries == 0xFFFF || end.directorySize == Max32 || end.directoryOffset == Max32;
  if (at >= Locator64Size && U32(data + at - Locator64Size) == Locator64Signature)
  {
    const unsigned char* l = data + at - Locator64Size;
    const std::uint64_t offset = U64(l + 8);
    if (offset > size || size - offset < End64Size || offset + End64Size > at - Locator64Size ||
      U32(data + offset) != End64Signature)
    {
      error = name + ": its ZIP64 end record locator points to byte " + std::to_string(offset) +
        ", where there is no ZIP64 end record (truncated or corrupt zip)";
      return false;
    }
    const unsigned char* r = data + offset;
    if (U32(r + 16) != 0 || U32(r + 20) != 0 || U64(r + 24) != U64(r + 32))
    {
      error = name + ": a zip split over several disks, which is not supported";
      return false;
    }
    end.entries = U64(r + 32);
    end.directorySize = U64(r + 40);
    end.directoryOffset = U64(r + 48);
    directoryEnd = offset;
  }
  else if (wants64)
  {
    error = name + ": its end record needs a ZIP64 record that is not there (truncated or "
                   "corrupt zip)";
    return false;
  }
  if (end.directoryOffset > directoryEnd || end.directorySize != directoryEnd - end.directoryOffset)
  {
    error = name + ": its central directory (" + std::to_string(end.directorySize) +
      " bytes at byte " + std::to_string(end.directoryOffset) +
      ") does not end where the end record starts (byte " + std::to_string(directoryEnd) +
      "): truncated, or data before the zip";
    return false;
  }
  // Each entry takes at least 46 bytes of directory: a count beyond that is a lie.
  if (end.entries > end.directorySize / CentralSize)
  {
    error = name + ": its end record claims " + std::to_string(end.entries) +
      " entries, more than " + std::to_string(end.directorySize) +
      " bytes of central directory can hold";
    return false;
  }
  return true;
}

// The ZIP64 extra field of a central header: the 8-byte values for the fields set to 0xFFFFFFFF.
bool ReadZip64Extra(const unsigned char* extra, std::size_t length, Entry& entry,
  std::uint64_t& localOffset, bool needSize, bool needCompressed, bool needOffset)
{
  std::size_t at = 0;
  while (at + 4 <= length)
  {
    const std::uint16_t id = U16(extra + at), n = U16(extra + at + 2);
    if (at + 4 + n > length)
      return false;
    if (id == 0x0001)
    {
      const unsigned char* p = extra + at + 4;
      std::size_t left = n;
      auto take = [&](std::uint64_t& value) {
        if (left < 8)
          return false;
        value = U64(p);
        p += 8;
        left -= 8;
        return true;
      };
      return (!needSize || take(entry.size)) && (!needCompressed || take(entry.compressedSize)) &&
        (!needOffset || take(localOffset));
    }
    at += 4 + n;
  }
  return !needSize && !needCompressed && !needOffset;
}

bool ReadCentral(const unsigned char* data, std::size_t size, const std::string& name,
  std::uint64_t& at, std::uint64_t directoryEnd, Entry& entry, std::uint64_t& localOffset,
  std::string& error)
{
  const std::string where = name + ": central directory entry at byte " + std::to_string(at);
  const unsigned char* c = data + at;
  if (directoryEnd - at < CentralSize || U32(c) != CentralSignature)
  {
    error = where + " is not a central directory header (corrupt zip)";
    return false;
  }
  const std::uint16_t flags = U16(c + 8);
  entry.method = U16(c + 10);
  entry.crc = U32(c + 16);
  entry.compressedSize = U32(c + 20);
  entry.size = U32(c + 24);
  const std::size_t nameLength = U16(c + 28), extraLength = U16(c + 30),
                    commentLength = U16(c + 32);
  localOffset = U32(c + 42);
  if (directoryEnd - at - CentralSize < nameLength + extraLength + commentLength)
  {
    error = where + " runs past the end of the directory (corrupt zip)";
    return false;
  }
  entry.name.assign(reinterpret_cast<const char*>(c + CentralSize), nameLength);
  if (!ReadZip64Extra(c + CentralSize + nameLength, extraLength, entry, localOffset,
        entry.size == Max32, entry.compressedSize == Max32, localOffset == Max32))
  {
    error = where + " (" + entry.name + ") lacks the ZIP64 sizes its header calls for";
    return false;
  }
  at += CentralSize + nameLength + extraLength + commentLength;
  if (flags & 0x41)
  {
    error = name + ": entry " + entry.name + " is encrypted, which .trx does not allow";
    return false;
  }
  if (entry.method != 0 && entry.method != 8)
  {
    error = name + ": entry " + entry.name + " uses compression method " +
      std::to_string(entry.method) + "; only stored (0) and deflated (8) are supported";
    return false;
  }
  if (entry.method == 0 && entry.compressedSize != entry.size)
  {
    error = name + ": stored entry " + entry.name + " has a compressed size (" +
      std::to_string(entry.compressedSize) + ") unlike its size (" + std::to_string(entry.size) +
      ")";
    return false;
  }
  (void)size;
  return true;
}

// The local header at `localOffset` must be a local header for the same entry; its data follows.
bool ReadLocal(const unsigned char* data, std::size_t size, const std::string& name,
  std::uint64_t localOffset, std::uint64_t directoryOffset, Entry& entry, std::string& error)
{
  if (localOffset > directoryOffset || directoryOffset - localOffset < LocalSize ||
    U32(data + localOffset) != LocalSignature)
  {
    error = name + ": entry " + entry.name + " points to byte " + std::to_string(localOffset) +
      ", where there is no local header (truncated or corrupt zip)";
    return false;
  }
  const unsigned char* l = data + localOffset;
  const std::uint64_t dataOffset = localOffset + LocalSize + U16(l + 26) + U16(l + 28);
  if (U16(l + 26) != entry.name.size() ||
    std::memcmp(l + LocalSize, entry.name.data(), std::min<std::size_t>(entry.name.size(),
      size - localOffset - LocalSize)) != 0 || U16(l + 8) != entry.method)
  {
    error = name + ": the local header of entry " + entry.name +
      " disagrees with its central directory entry (corrupt zip)";
    return false;
  }
  if (dataOffset > directoryOffset || directoryOffset - dataOffset < entry.compressedSize)
  {
    error = name + ": entry " + entry.name + " (" + std::to_string(entry.compressedSize) +
      " bytes at byte " + std::to_string(dataOffset) +
      ") runs past the start of the central directory (byte " + std::to_string(directoryOffset) +
      "): truncated or corrupt zip";
    return false;
  }
  entry.dataOffset = dataOffset;
  return true;
}
} // namespace

bool ReadDirectory(const unsigned char* data, std::size_t size, const std::string& name,
  std::vector<Entry>& entries, std::string& error)
{
  entries.clear();
  EndRecord end;
  if (!FindEnd(data, size, name, end, error))
    return false;
  std::vector<std::uint64_t> locals;
  entries.reserve(end.entries);
  locals.reserve(end.entries);
  std::uint64_t at = end.directoryOffset;
  const std::uint64_t directoryEnd = end.directoryOffset + end.directorySize;
  for (std::uint64_t i = 0; i < end.entries; ++i)
  {
    Entry entry;
    std::uint64_t localOffset = 0;
    if (!ReadCentral(data, size, name, at, directoryEnd, entry, localOffset, error) ||
      !ReadLocal(data, size, name, localOffset, end.directoryOffset, entry, error))
      return false;
    entries.push_back(std::move(entry));
    locals.push_back(localOffset);
  }
  // Entries must not overlap: otherwise a small file could name the same bytes many times and
  // make the reader's output many times its size.
  std::vector<std::size_t> order(entries.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return locals[a] < locals[b];
  });
  for (std::size_t k = 1; k < order.size(); ++k)
  {
    const Entry& previous = entries[order[k - 1]];
    if (previous.dataOffset + previous.compressedSize > locals[order[k]])
    {
      error = name + ": entries " + previous.name + " and " + entries[order[k]].name +
        " overlap in the file (corrupt or malicious zip)";
      return false;
    }
  }
  return true;
}

std::uint32_t Crc32(std::uint32_t crc, const void* data, std::size_t size)
{
  const unsigned char* p = static_cast<const unsigned char*>(data);
  while (size > 0)
  {
    const uInt n = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, p, n));
    p += n;
    size -= n;
  }
  return crc;
}

bool Inflate(const unsigned char* data, const Entry& entry, const std::string& name,
  Column<unsigned char>& out, std::string& error)
{
  const std::string what = name + ": deflated entry " + entry.name;
  if (entry.size > entry.compressedSize * MaxDeflateRatio + DeflateSlack)
  {
    error = what + " claims " + std::to_string(entry.size) + " bytes from " +
      std::to_string(entry.compressedSize) + " compressed, more than deflate can produce";
    return false;
  }
  out.Clear();
  if (entry.size > SIZE_MAX || !out.ReserveExactly(static_cast<std::size_t>(entry.size)))
  {
    error = what + ": not enough memory for its " + std::to_string(entry.size) + " bytes";
    return false;
  }
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK)
  {
    error = what + ": zlib could not start inflating";
    return false;
  }
  const unsigned char* in = data + entry.dataOffset;
  std::uint64_t inLeft = entry.compressedSize, outDone = 0;
  int status = Z_OK;
  bool tooLong = false;
  for (;;)
  {
    if (z.avail_in == 0 && inLeft > 0)
    {
      z.next_in = const_cast<Bytef*>(in);
      z.avail_in = static_cast<uInt>(std::min<std::uint64_t>(inLeft, 1u << 30));
      in += z.avail_in;
      inLeft -= z.avail_in;
    }
    // Once the declared size is there, one spare byte: a stream that goes on is an error.
    unsigned char spare = 0;
    const bool full = outDone == entry.size;
    z.next_out = full ? &spare : out.Data() + outDone;
    z.avail_out = full ? 1 : static_cast<uInt>(std::min<std::uint64_t>(entry.size - outDone, 1u << 30));
    const uInt before = z.avail_out;
    status = inflate(&z, Z_NO_FLUSH);
    const uInt produced = before - z.avail_out;
    if (full && produced)
    {
      tooLong = true;
      break;
    }
    outDone += produced;
    if (status != Z_OK) // Z_STREAM_END, or no progress possible (input exhausted), or corrupt
      break;
  }
  const std::string zmsg = z.msg ? z.msg : "invalid data";
  inflateEnd(&z);
  if (tooLong || status != Z_STREAM_END || outDone != entry.size)
  {
    error = what +
      (tooLong ? " inflates to more than its declared " + std::to_string(entry.size) + " bytes"
        : status == Z_DATA_ERROR ? " is corrupt (zlib: " + zmsg + ")"
        : status == Z_MEM_ERROR ? ": not enough memory to inflate it"
        : status == Z_STREAM_END ? " ends early: " + std::to_string(outDone) + " of its " +
            std::to_string(entry.size) + " bytes"
        : " is truncated: its deflate stream stops after " + std::to_string(outDone) + " of " +
            std::to_string(entry.size) + " bytes");
    return false;
  }
  out.Resize(static_cast<std::size_t>(entry.size));
  if (Crc32(0, out.Data(), out.Size()) != entry.crc)
  {
    error = what + " fails its CRC-32 check (corrupt data)";
    return false;
  }
  return true;
}

bool Writer::Open(const std::string& path, std::string& error)
{
  this->Path = path;
  return this->File.Open(path, error);
}

bool Writer::Put(const void* data, std::size_t size, std::string& error)
{
  if (!this->File.Write(data, size))
  {
    error = this->File.Error();
    return false;
  }
  this->Offset += size;
  return true;
}

bool Writer::Begin(const std::string& name, std::uint64_t size, std::string& error)
{
  Entry entry;
  entry.name = name;
  entry.size = entry.compressedSize = size;
  entry.dataOffset = this->Offset;
  const bool big = size >= Max32;
  unsigned char header[LocalSize + 20] = {};
  Put32(header, LocalSignature);
  Put16(header + 4, big ? 45 : 10); // version needed: 4.5 for ZIP64, 1.0 for stored
  Put16(header + 6, 0x0800);        // names are UTF-8
  Put16(header + 12, 0x21);         // 1980-01-01: reproducible files
  Put32(header + 18, big ? Max32 : size);
  Put32(header + 22, big ? Max32 : size);
  Put16(header + 26, name.size());
  Put16(header + 28, big ? 20 : 0);
  if (big)
  {
    Put16(header + LocalSize, 0x0001);
    Put16(header + LocalSize + 2, 16);
    Put64(header + LocalSize + 4, size);
    Put64(header + LocalSize + 12, size);
  }
  this->CrcOffset = this->Offset + 14;
  this->Crc = 0;
  this->Written = 0;
  this->Entries.push_back(std::move(entry));
  return this->Put(header, LocalSize, error) && this->Put(name.data(), name.size(), error) &&
    this->Put(header + LocalSize, big ? 20 : 0, error);
}

bool Writer::Write(const void* data, std::size_t size, std::string& error)
{
  this->Crc = Crc32(this->Crc, data, size);
  this->Written += size;
  return this->Put(data, size, error);
}

bool Writer::End(std::string& error)
{
  Entry& entry = this->Entries.back();
  if (this->Written != entry.size)
  {
    error = this->Path + ": entry " + entry.name + " got " + std::to_string(this->Written) +
      " bytes, not the " + std::to_string(entry.size) + " it was begun with";
    return false;
  }
  entry.crc = this->Crc;
  unsigned char crc[4];
  Put32(crc, this->Crc);
  if (!this->File.PatchAt(this->CrcOffset, crc, 4, this->Offset))
  {
    error = this->File.Error();
    return false;
  }
  return true;
}

bool Writer::PutCentral(std::string& error)
{
  for (const Entry& entry : this->Entries)
  {
    const bool bigSize = entry.size >= Max32, bigOffset = entry.dataOffset >= Max32;
    unsigned char header[CentralSize + 28] = {};
    unsigned char* extra = header + CentralSize;
    std::size_t extraLength = 0;
    if (bigSize || bigOffset)
    {
      Put16(extra, 0x0001);
      extraLength = 4;
      if (bigSize)
      {
        Put64(extra + extraLength, entry.size);
        Put64(extra + extraLength + 8, entry.size);
        extraLength += 16;
      }
      if (bigOffset)
      {
        Put64(extra + extraLength, entry.dataOffset);
        extraLength += 8;
      }
      Put16(extra + 2, extraLength - 4);
    }
    Put32(header, CentralSignature);
    Put16(header + 4, 0x0300 | 45); // made by: Unix, 4.5
    Put16(header + 6, bigSize || bigOffset ? 45 : 10);
    Put16(header + 8, 0x0800);
    Put16(header + 14, 0x21);
    Put32(header + 16, entry.crc);
    Put32(header + 20, bigSize ? Max32 : entry.size);
    Put32(header + 24, bigSize ? Max32 : entry.size);
    Put16(header + 28, entry.name.size());
    Put16(header + 30, extraLength);
    Put32(header + 38, 0100644u << 16); // a regular file, rw-r--r--
    Put32(header + 42, bigOffset ? Max32 : entry.dataOffset);
    if (!this->Put(header, CentralSize, error) ||
      !this->Put(entry.name.data(), entry.name.size(), error) ||
      !this->Put(extra, extraLength, error))
      return false;
  }
  return true;
}

bool Writer::Finish(std::string& error)
{
  const std::uint64_t directoryOffset = this->Offset;
  if (!this->PutCentral(error))
    return false;
  const std::uint64_t directorySize = this->Offset - directoryOffset;
  const std::uint64_t count = this->Entries.size();
  if (count >= 0xFFFF || directoryOffset >= Max32 || directorySize >= Max32)
  {
    unsigned char record[End64Size + Locator64Size] = {};
    const std::uint64_t recordOffset = this->Offset;
    Put32(record, End64Signature);
    Put64(record + 4, End64Size - 12);
    Put16(record + 12, 0x0300 | 45);
    Put16(record + 14, 45);
    Put64(record + 24, count);
    Put64(record + 32, count);
    Put64(record + 40, directorySize);
    Put64(record + 48, directoryOffset);
    unsigned char* locator = record + End64Size;
    Put32(locator, Locator64Signature);
    Put64(locator + 8, recordOffset);
    Put32(locator + 16, 1);
    if (!this->Put(record, sizeof(record), error))
      return false;
  }
  unsigned char end[EndSize] = {};
  Put32(end, EndSignature);
  Put16(end + 8, std::min<std::uint64_t>(count, 0xFFFF));
  Put16(end + 10, std::min<std::uint64_t>(count, 0xFFFF));
  Put32(end + 12, std::min<std::uint64_t>(directorySize, Max32));
  Put32(end + 16, std::min<std::uint64_t>(directoryOffset, Max32));
  if (!this->Put(end, EndSize, error))
    return false;
  return this->File.Close(error);
}
} // namespace zip
} // namespace dti
