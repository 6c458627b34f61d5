#include "vtkDTINrrdReaderChecks.h"

#include <vtksys/SystemTools.hxx>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <mutex>

namespace dtivtk
{
namespace nrrdio
{
bool CheckReadableFile(const std::string& path, std::string& error)
{
  if (vtksys::SystemTools::FileIsDirectory(path))
  {
    error = "it is a directory, expected a file";
    return false;
  }
  if (!vtksys::SystemTools::FileExists(path))
  {
    error = "it does not exist";
    return false;
  }
  if (access(path.c_str(), R_OK) != 0)
  {
    error = "it is not readable (no read permission)";
    return false;
  }
  return true;
}

namespace
{
// Teem's error reporting (biff) and some of its state are global: one Teem call at a time.
std::mutex& TeemMutex()
{
  static std::mutex mutex;
  return mutex;
}

// Teem's error text (several lines, innermost last), joined into one line.
std::string TakeTeemError()
{
  char* text = biffGetDone(NRRD);
  std::string message = text ? text : "";
  free(text);
  std::string line;
  for (const std::string& part : vtksys::SystemTools::SplitString(message, '\n'))
  {
    const std::size_t first = part.find_first_not_of(" \t\r");
    const std::size_t last = part.find_last_not_of(" \t\r");
    const std::string trimmed =
      first == std::string::npos ? std::string() : part.substr(first, last - first + 1);
    if (!trimmed.empty())
    {
      line += (line.empty() ? "" : "; ") + trimmed;
    }
  }
  return line.empty() ? "unknown Teem error" : line;
}

// The single detached data file's path, relative to the header's folder when not absolute.
std::string DataFileOf(const NrrdIoState* io)
{
  std::string dataFile = io->dataFN[0];
  if (!vtksys::SystemTools::FileIsFullPath(dataFile) && io->path)
  {
    dataFile = std::string(io->path) + "/" + dataFile;
  }
  return dataFile;
}

// The byte count a detached data file must hold: raw files by their size, gzip files by
// their trailer (ISIZE, the uncompressed size modulo 2^32 of a single-member gzip stream, which
// is what Teem, Slicer and ITK write), text files by a lower bound. Teem itself reads the
// first bytes of a longer file without complaint, which would pass on a header whose "sizes" are wrong. Returns false with
// `error` on a mismatch; files it cannot check (skips, several data files) pass.
bool CheckDataFileSize(
  const char* fileName, const Nrrd* nrrd, const NrrdIoState* io, std::string& error)
{
  const bool raw = io->encoding == nrrdEncodingRaw;
  const bool gzip = io->encoding == nrrdEncodingGzip;
  const bool ascii = io->encoding == nrrdEncodingAscii;
  const bool hex = io->encoding == nrrdEncodingHex;
  // (io->byteSkip is reset once the data file is opened: the header's "seen" flags tell.)
  // Data attached to the header (no "data file"): only a gzip stream, which runs to the end
  // of the file, can be checked (Teem 1.12 also leaks its zlib state on truncated gzip data,
  // which this check avoids for the common case).
  const bool attached = io->dataFNArr->len == 0;
  // A single detached data file must be a readable file (Teem would say "fread got only 0
  // things" of a directory).
  std::string why;
  if (!attached && io->dataFNArr->len == 1 && io->dataFN && io->dataFN[0] && io->dataFN[0][0] &&
    !CheckReadableFile(DataFileOf(io), why))
  {
    error = "the data file '" + DataFileOf(io) + "' (the header's \"data file\" field) cannot " +
      "be read: " + why;
    return false;
  }
  if ((!raw && !gzip && !ascii && !hex) || (attached && !gzip) ||
    (!attached && io->dataFNArr->len != 1) || io->seen[nrrdField_byte_skip] ||
    io->seen[nrrdField_line_skip] || nrrd->type == nrrdTypeBlock ||
    (!attached && (!io->dataFN || !io->dataFN[0])))
  {
    return true;
  }
  const std::string dataFile = attached ? std::string(fileName) : DataFileOf(io);
  const unsigned long long expected =
    static_cast<unsigned long long>(nrrdElementNumber(nrrd)) * nrrdElementSize(nrrd);
  const unsigned long long bytes = vtksys::SystemTools::FileLength(dataFile);
  if (raw && bytes != expected)
  {
    error = "the data file '" + dataFile + "' has " + std::to_string(bytes) +
      " bytes, but the header's sizes and type need " + std::to_string(expected);
    return false;
  }
  // Text encodings cannot hold more than one value per 2 bytes (ascii: digit and separator)
  // or one byte per 2 characters (hex): checked before Teem allocates what the sizes claim.
  const unsigned long long values = static_cast<unsigned long long>(nrrdElementNumber(nrrd));
  if ((ascii && values > bytes / 2 + 1) || (hex && 2 * expected > bytes))
  {
    error = "the " + std::string(ascii ? "ascii" : "hex") + " data file '" + dataFile +
      "' has only " + std::to_string(bytes) + " bytes, too few for the " +
      std::to_string(values) + " values the header's sizes give";
    return false;
  }
  if (gzip && bytes >= 18)
  {
    std::ifstream in(dataFile, std::ios::binary);
    unsigned char trailer[4] = { 0, 0, 0, 0 };
    in.seekg(-4, std::ios::end);
    if (in.read(reinterpret_cast<char*>(trailer), 4))
    {
      const unsigned long long isize = trailer[0] | (trailer[1] << 8) | (trailer[2] << 16) |
        (static_cast<unsigned long long>(trailer[3]) << 24);
      if (isize != (expected & 0xffffffffULL))
      {
        error = "the gzip data file '" + dataFile + "' says (in its trailer) that it holds " +
          std::to_string(isize) + " bytes, but the header's sizes and type need " +
          std::to_string(expected) + ": the file is truncated or the sizes are wrong";
        return false;
      }
    }
  }
  return true;
}

} // namespace

bool LoadNrrd(const char* fileName, bool headerOnly, Nrrd* nrrd, std::string& error)
{
  std::lock_guard<std::mutex> lock(TeemMutex());
  NrrdIoState* io = nrrdIoStateNew();
  nrrdIoStateSet(io, nrrdIoStateSkipData, headerOnly ? AIR_TRUE : AIR_FALSE);
  bool ok = true;
  if (nrrdLoad(nrrd, fileName, io))
  {
    error = TakeTeemError();
    ok = false;
  }
  else if (headerOnly)
  {
    ok = CheckDataFileSize(fileName, nrrd, io, error);
  }
  nrrdIoStateNix(io);
  return ok;
}

double ReadBytes(const Nrrd* nrrd, const dti::nrrd::Interpretation& g, bool flags)
{
  const double points = static_cast<double>(g.dimensions[0]) *
    static_cast<double>(g.dimensions[1]) * static_cast<double>(g.dimensions[2]);
  const double samples = static_cast<double>(nrrdElementNumber(nrrd)) *
    static_cast<double>(nrrdElementSize(nrrd));
  double output = samples; // scalars, lists and DWI keep the file's values and type
  if (dti::nrrd::IsTensor(g.content) || g.content == dti::nrrd::Content::Vector3)
  {
    const double valueSize = nrrd->type == nrrdTypeDouble ? 8.0 : 4.0;
    const double perVoxel = dti::nrrd::IsTensor(g.content) ? 9.0 : 3.0;
    const double mask = dti::nrrd::IsMasked(g.content) ? 1.0 : 0.0;
    output = points * (perVoxel + mask) * valueSize;
  }
  return samples + output + (flags ? points : 0.0);
}
} // namespace nrrdio
} // namespace dtivtk
