// DTITck.cxx: MRtrix3 track files (.tck) and track scalar files (.tsf), read and written.
//
// Both are a text header ("mrtrix tracks" / "mrtrix track scalars", then "key: value" lines
// that may repeat, then "END") and a float32 body at the byte offset of "file: . OFFSET":
// xyz triplets in RAS mm (.tck) or one value a vertex (.tsf); a NaN ends a streamline, an Inf
// ends the file. The body is read once, from the mapping into the output column, which is
// reserved from the file's size (never from a count in the header).
#include "DTITractogram.h"

#include "DTIMappedFile.h"
#include "DTITractogramBytes.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

namespace dti
{
namespace
{
using namespace tractbytes;

constexpr const char* kTracksMagic = "mrtrix tracks";
constexpr const char* kScalarsMagic = "mrtrix track scalars";

std::string Trim(const std::string& s)
{
  const std::size_t begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos)
    return "";
  const std::size_t end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

// The value as numbers when it is nothing but finite numbers separated by blanks or commas
// ("0.5", "0000000100", "1,2,3") of at most 15 significant digits each; empty otherwise (text
// such as "file: . 345" or "timestamp: 1797611199.3897302151").
std::vector<double> NumbersOf(const std::string& value)
{
  std::vector<double> numbers;
  const char* p = value.c_str();
  while (*p)
  {
    while (*p == ' ' || *p == '\t' || *p == ',')
      ++p;
    if (!*p)
      break;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v) || (*end && *end != ' ' && *end != '\t' && *end != ','))
      return {};
    // More than 15 significant digits (tckgen's timestamp) would not survive a double: text.
    int digits = 0;
    bool leading = true;
    for (const char* d = p; d < end && *d != 'e' && *d != 'E'; ++d)
      if (*d >= '0' && *d <= '9' && !(leading && *d == '0'))
        ++digits, leading = false;
    if (digits > 15)
      return {};
    numbers.push_back(v);
    p = end;
  }
  return numbers;
}

struct MrtrixHeader
{
  bool swap = false;          ///< the body's byte order is not the host's
  std::size_t dataOffset = 0; ///< first byte of the body
  std::vector<TractHeaderEntry> entries;
  long long count = -1; ///< the "count" key, -1 when absent
  bool haveType = false, haveFile = false;
};

// One "key: value" line of the header into `header`; false with `error` on a line that is not
// one or a datatype / file this reader cannot use.
bool ParseEntry(const std::string& content, std::size_t line, const std::string& name,
  std::size_t fileSize, MrtrixHeader& header, std::string& error)
{
  const std::size_t colon = content.find(':');
  if (colon == std::string::npos)
  {
    error = name + ": header line " + std::to_string(line) + " ('" + content.substr(0, 60) +
      "') is not 'key: value'";
    return false;
  }
  TractHeaderEntry entry;
  entry.key = Trim(content.substr(0, colon));
  entry.text = Trim(content.substr(colon + 1));
  if (entry.key == "datatype")
  {
    if (entry.text != "Float32LE" && entry.text != "Float32BE")
    {
      error = name + ": datatype is '" + entry.text + "', expected Float32LE or Float32BE";
      return false;
    }
    header.swap = (entry.text == "Float32LE") != HostIsLittleEndian();
    header.haveType = true;
  }
  else if (entry.key == "file")
  {
    std::istringstream in(entry.text);
    std::string dot;
    unsigned long long offset = 0;
    if (!(in >> dot >> offset) || dot != ".")
    {
      error = name + ": 'file: " + entry.text +
        "' is not supported, expected 'file: . OFFSET' (the data in the same file)";
      return false;
    }
    header.dataOffset = offset > fileSize ? fileSize + 1 : static_cast<std::size_t>(offset);
    header.haveFile = true;
  }
  else
  {
    entry.numbers = NumbersOf(entry.text);
    if (entry.key == "count" && entry.numbers.size() == 1 && entry.numbers[0] >= 0)
      header.count = static_cast<long long>(std::min(entry.numbers[0], 9e18));
  }
  header.entries.push_back(std::move(entry));
  return true;
}

// After END at byte `end` (`lines` lines read): the keys a body needs, and its offset.
bool CheckHeader(const MrtrixHeader& header, bool ended, std::size_t lines, std::size_t end,
  std::size_t fileSize, const std::string& name, std::string& error)
{
  if (!ended)
    error = name + (lines == 0 ? ": empty file, expected an MRtrix3 header"
                               : ": the header has no END line (truncated file?)");
  else if (!header.haveType || !header.haveFile)
    error = name + ": the header lacks '" + (header.haveType ? "file: . OFFSET" : "datatype") +
      "'";
  else if (header.dataOffset > fileSize)
    error = name + ": the data offset " + std::to_string(header.dataOffset) +
      " is past the end of the file (" + std::to_string(fileSize) + " bytes)";
  else if (header.dataOffset < end)
    error = name + ": the data offset " + std::to_string(header.dataOffset) +
      " is inside the header (which ends at byte " + std::to_string(end) + ")";
  return error.empty();
}

// Reads the header up to END; on failure `error` names the file and the line. `data` holds the
// file's first `size` bytes (all of it, or enough for the header); the file has `fileSize`
// bytes (0: `size`).
bool ParseMrtrixHeader(const unsigned char* data, std::size_t size, const std::string& name,
  const char* magic, MrtrixHeader& header, std::string& error, std::size_t fileSize = 0)
{
  if (fileSize == 0)
    fileSize = size;
  const char* text = reinterpret_cast<const char*>(data);
  std::size_t at = 0, line = 0;
  bool ended = false;
  error.clear();
  while (at < size && !ended)
  {
    const void* newline = std::memchr(text + at, '\n', size - at);
    if (!newline)
      break; // no END before the end of the file
    const std::size_t next = static_cast<const char*>(newline) - text;
    const std::string content = Trim(std::string(text + at, next - at));
    at = next + 1;
    if (++line == 1 && content != magic)
    {
      error = name + ": the first line is not '" + magic + "' (not an MRtrix3 " +
        (std::string(magic) == kTracksMagic ? ".tck" : ".tsf") + " file)";
      return false;
    }
    ended = content == "END";
    if (line > 1 && !ended && !content.empty() &&
      !ParseEntry(content, line, name, fileSize, header, error))
      return false;
  }
  return CheckHeader(header, ended, line, at, fileSize, name, error);
}

// "x.tck: vertex 12 (byte 4096)": where a body value is, for errors.
std::string Where(const std::string& name, std::size_t value, std::size_t byte)
{
  return name + ": value " + std::to_string(value) + " (byte " + std::to_string(byte) + ")";
}

// Where the body's bytes come from: memory (ParseTck), or a file read block by block into one
// small buffer (ReadTck: the output plus 1 MiB, no mapping's pages in the process's memory).
struct BodySource
{
  const unsigned char* memory = nullptr; ///< the body, or null: read from `fd`
  int fd = -1;
  std::size_t offset = 0; ///< of the body in the file
  std::vector<unsigned char> buffer;

  /// `count` triplets from triplet `first` on, or null when the file cannot be read.
  const unsigned char* Get(std::size_t first, std::size_t count)
  {
    if (this->memory)
      return this->memory + 12 * first;
    this->buffer.resize(12 * count);
    std::size_t done = 0;
    while (done < this->buffer.size())
    {
      const ssize_t got = ::pread(this->fd, this->buffer.data() + done,
        this->buffer.size() - done, static_cast<off_t>(this->offset + 12 * first + done));
      if (got <= 0)
        return nullptr;
      done += static_cast<std::size_t>(got);
    }
    return this->buffer.data();
  }
};

// Triplets read from the source between two looks at the progress callback (1 MiB).
constexpr std::size_t kBlock = 87381;

// After the body: an end marker was there, the last streamline's vertices without a NaN kept
// (with a warning), the column's size set.
bool EndBody(bool ended, std::uint64_t vertices, std::size_t end, const std::string& name,
  Tractogram& out, std::string& error, const TractReadOptions& options)
{
  if (!ended)
  {
    error = name + ": the data end at byte " + std::to_string(end) +
      " without the Inf triplet that ends a .tck file (truncated file?)";
    return false;
  }
  const std::uint64_t last = out.offsets[out.offsets.Size() - 1];
  if (vertices > last)
  {
    Warn(options, name + ": the last streamline (" + std::to_string(vertices - last) +
        " vertices) has no NaN triplet before the end of the file; kept");
    if (!out.offsets.Push(vertices))
    {
      error = name + ": not enough memory for the streamline offsets";
      return false;
    }
  }
  out.positions.bytes.Resize(static_cast<std::size_t>(vertices) * 12);
  return true;
}

// Reads the triplets of a .tck body into `out`; false with `error` on a bad triplet, a missing
// end marker or when aborted.
bool ParseTckBody(BodySource& source, std::size_t bytes, std::size_t offset,
  const std::string& name, bool swap, Tractogram& out, std::string& error,
  const TractReadOptions& options)
{
  const std::size_t triplets = bytes / 12;
  if (!out.positions.bytes.ReserveExactly(triplets * 12) || !out.offsets.Push(0))
  {
    error = name + ": not enough memory for " + std::to_string(triplets) + " vertices";
    return false;
  }
  std::uint32_t* values = reinterpret_cast<std::uint32_t*>(out.positions.bytes.Data());
  std::uint64_t vertices = 0;
  bool ended = false;
  const unsigned char* block = nullptr;
  for (std::size_t i = 0; i < triplets; ++i)
  {
    if (i % kBlock == 0)
    {
      if (i > 0 && !Continue(options, double(i) / double(triplets)))
      {
        error = "aborted";
        return false;
      }
      block = source.Get(i, std::min(kBlock, triplets - i));
      if (!block)
      {
        error = name + ": cannot read the data at byte " + std::to_string(offset + 12 * i);
        return false;
      }
    }
    const unsigned char* p = block + 12 * (i % kBlock);
    const std::uint32_t x = Load32(p, swap), y = Load32(p + 4, swap), z = Load32(p + 8, swap);
    if (!NonFiniteBits(x) && !NonFiniteBits(y) && !NonFiniteBits(z))
    {
      std::uint32_t* v = values + 3 * vertices++;
      v[0] = x;
      v[1] = y;
      v[2] = z;
    }
    else if (NaNBits(x) && NaNBits(y) && NaNBits(z))
    {
      if (!out.offsets.Push(vertices))
      {
        error = name + ": not enough memory for the streamline offsets";
        return false;
      }
    }
    else if (InfBits(x) && InfBits(y) && InfBits(z))
    {
      ended = true;
      break;
    }
    else
    {
      error = Where(name, i, offset + 12 * i) +
        ": a triplet that mixes finite, NaN and Inf coordinates (expected a vertex, a NaN "
        "triplet ending a streamline or an Inf triplet ending the file)";
      return false;
    }
  }
  return EndBody(ended, vertices, offset + bytes, name, out, error, options);
}
} // namespace

namespace
{
// The .tck whose first `size` bytes are `data` (the file has `fileSize`), its body from `source`.
bool ParseTckFrom(const unsigned char* data, std::size_t size, std::size_t fileSize,
  BodySource& source, const std::string& name, Tractogram& out, std::string& error,
  const TractReadOptions& options)
{
  out = Tractogram();
  MrtrixHeader header;
  if (!ParseMrtrixHeader(data, size, name, kTracksMagic, header, error, fileSize))
    return false;
  const std::size_t bytes = fileSize - header.dataOffset;
  // Points at most the body's size; offsets at most one a vertex (a NaN triplet each).
  const double needed = double(bytes) +
    8.0 * (header.count >= 0 ? std::min<double>(double(header.count) + 1, bytes / 12.0 + 1) : 1);
  if (!FitsLimit(options, needed, name, error))
    return false;
  out.positions.name = "Points";
  out.positions.components = 3;
  out.positions.type = TractValueType::Float32;
  source.offset = header.dataOffset;
  if (source.memory)
    source.memory = data + header.dataOffset;
  if (!ParseTckBody(source, bytes, header.dataOffset, name, header.swap, out, error, options))
  {
    out = Tractogram();
    return false;
  }
  if (header.count >= 0 && static_cast<std::size_t>(header.count) != out.Streamlines())
  {
    Warn(options, name + ": the header's count is " + std::to_string(header.count) +
        " but the file holds " + std::to_string(out.Streamlines()) + " streamlines");
  }
  out.header = std::move(header.entries);
  Continue(options, 1.0);
  return true;
}

// The file's first bytes, enough for its header (up to END, doubling from 64 KiB).
bool ReadHead(int fd, std::size_t fileSize, std::vector<unsigned char>& head)
{
  std::size_t want = std::min<std::size_t>(fileSize, 65536);
  for (;;)
  {
    head.resize(want);
    std::size_t done = 0;
    while (done < want)
    {
      const ssize_t got = ::pread(fd, head.data() + done, want - done, static_cast<off_t>(done));
      if (got <= 0)
        return false;
      done += static_cast<std::size_t>(got);
    }
    const std::string text(head.begin(), head.end());
    if (want == fileSize || text.find("\nEND\n") != std::string::npos ||
      text.find("\nEND\r\n") != std::string::npos)
      return true;
    want = std::min(fileSize, 2 * want);
  }
}
} // namespace

bool ParseTck(const unsigned char* data, std::size_t size, const std::string& name,
  Tractogram& out, std::string& error, const TractReadOptions& options)
{
  BodySource source;
  source.memory = data ? data : reinterpret_cast<const unsigned char*>("");
  return ParseTckFrom(data, size, size, source, name, out, error, options);
}

bool ReadTck(const std::string& path, Tractogram& out, std::string& error,
  const TractReadOptions& options)
{
  struct stat info;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode))
  {
    const bool directory = fd >= 0 && S_ISDIR(info.st_mode);
    error = directory ? path + " is a directory, not a file"
                      : "cannot open " + path + ": " + std::strerror(errno);
    if (fd >= 0)
      ::close(fd);
    if (fd < 0 || directory)
      return false;
    // Not a regular file (a pipe): read it whole.
    MappedFile file;
    error.clear();
    return file.Open(path, error) && ParseTck(file.Data(), file.Size(), path, out, error, options);
  }
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
  std::vector<unsigned char> head;
  BodySource source;
  source.fd = fd;
  const std::size_t size = static_cast<std::size_t>(info.st_size);
  const bool ok = ReadHead(fd, size, head)
    ? ParseTckFrom(head.data(), head.size(), size, source, path, out, error, options)
    : (error = "cannot read " + path + ": " + std::strerror(errno), false);
  ::close(fd);
  return ok;
}

namespace
{
std::string LengthOf(const Tractogram& fibers, std::size_t s)
{
  return std::to_string(fibers.offsets[s + 1] - fibers.offsets[s]);
}

// The `count` values of a .tsf body at `body` into `values`, checked against the streamlines
// of `fibers` (each NaN ends one, which must then have all its values); `written` counts them.
bool TsfValues(const unsigned char* body, std::size_t count, std::size_t offset, bool swap,
  const std::string& name, const Tractogram& fibers, std::uint32_t* values, std::size_t& written,
  std::string& error)
{
  const std::size_t streamlines = fibers.Streamlines();
  std::size_t streamline = 0;
  bool ended = false;
  for (std::size_t i = 0; i < count && !ended; ++i)
  {
    const std::uint32_t v = Load32(body + 4 * i, swap);
    const bool past = streamline >= streamlines;
    if (!NonFiniteBits(v) && (past || written >= fibers.offsets[streamline + 1]))
      error = Where(name, i, offset + 4 * i) + ": more values than the " +
        (past ? std::to_string(streamlines) + " streamlines"
              : LengthOf(fibers, streamline) + " vertices of streamline " +
              std::to_string(streamline)) +
        " of the tractogram (a .tsf of another .tck?)";
    else if (NaNBits(v) && (past || written != fibers.offsets[streamline + 1]))
      error = Where(name, i, offset + 4 * i) + ": streamline " + std::to_string(streamline) +
        " ends after " + std::to_string(past ? 0 : written - fibers.offsets[streamline]) +
        " values, the tractogram has " +
        (past ? "only " + std::to_string(streamlines) + " streamlines"
              : LengthOf(fibers, streamline) + " vertices there") +
        " (a .tsf of another .tck?)";
    if (!error.empty())
      return false;
    if (!NonFiniteBits(v))
      values[written++] = v;
    else if (InfBits(v))
      ended = true;
    else
      ++streamline;
  }
  // tcksample ends a .tsf after the last NaN, without the Inf that ends a .tck: both are fine
  // when every streamline is complete.
  if (streamline != streamlines)
    error = name + (ended ? ": " + std::to_string(streamline) +
                        " streamlines of values, the tractogram has " +
                        std::to_string(streamlines) + " (a .tsf of another .tck?)"
                          : ": the values end after " + std::to_string(streamline) + " of the " +
                        std::to_string(streamlines) + " streamlines (truncated file?)");
  return error.empty();
}
} // namespace

bool ParseTsf(const unsigned char* data, std::size_t size, const std::string& name,
  const Tractogram& fibers, TractArray& out, std::string& error, const TractReadOptions& options)
{
  out = TractArray();
  MrtrixHeader header;
  if (!ParseMrtrixHeader(data, size, name, kScalarsMagic, header, error))
    return false;
  const std::size_t vertices = fibers.Vertices();
  // Exactly the tractogram's vertices: a longer body is refused below, before it is copied.
  if (!FitsLimit(options, 4.0 * vertices, name, error) || !out.bytes.ReserveExactly(4 * vertices))
  {
    if (error.empty())
      error = name + ": not enough memory for " + std::to_string(vertices) + " values";
    return false;
  }
  std::size_t written = 0;
  if (!TsfValues(data + header.dataOffset, (size - header.dataOffset) / 4, header.dataOffset,
        header.swap, name, fibers, reinterpret_cast<std::uint32_t*>(out.bytes.Data()), written,
        error))
    return false;
  out.components = 1;
  out.type = TractValueType::Float32;
  out.bytes.Resize(4 * written);
  return true;
}

bool ReadTsf(const std::string& path, const Tractogram& fibers, TractArray& out,
  std::string& error, const TractReadOptions& options)
{
  MappedFile file;
  if (!file.Open(path, error))
    return false;
  return ParseTsf(file.Data(), file.Size(), path, fibers, out, error, options);
}

} // namespace dti
