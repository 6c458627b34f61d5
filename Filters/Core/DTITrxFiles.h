// DTITrxFiles.h: where the arrays of a .trx lie (zip entries or the files of the directory
// form) and how they are read; private to the core (DTITrx.cxx, DTITrxFiles.cxx).
#pragma once

#include "DTIZip.h"

#include <cerrno>
#include <cstdint>
#include <fcntl.h>
#include <string>
#include <unistd.h>
#include <vector>

namespace dti
{
namespace trx
{
/// One array of a .trx: a zip entry (stored: `bytes` in the archive; deflated: `entry`), or a
/// file of the directory form (`file`).
struct Item
{
  std::string path; ///< inside the .trx: "positions.3.float32", "dpv/fa.float32"
  std::uint64_t size = 0;
  const unsigned char* bytes = nullptr;
  const unsigned char* archive = nullptr;
  const zip::Entry* entry = nullptr;
  std::string file;
  int fd = -1;                  ///< a zip read from a path: its descriptor, for pread
  std::uint64_t fileOffset = 0; ///< and where the stored entry's bytes start in it
};

/// A file descriptor to pread from: the zip's (borrowed) or a file of the directory form (owned).
struct Descriptor
{
  explicit Descriptor(int borrowed)
    : fd(borrowed)
  {
  }
  ~Descriptor()
  {
    if (this->owned)
      ::close(this->fd);
  }
  void Open(const std::string& path)
  {
    this->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    this->owned = this->fd >= 0;
  }
  bool Read(unsigned char* to, std::size_t n, std::uint64_t offset) const
  {
    while (n > 0)
    {
      const ssize_t got = ::pread(this->fd, to, n, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR)
        continue;
      if (got <= 0)
      {
        if (got == 0)
          errno = EIO; // shorter than listed: changed while being read
        return false;
      }
      to += got, n -= static_cast<std::size_t>(got), offset += static_cast<std::uint64_t>(got);
    }
    return true;
  }
  int fd = -1;
  bool owned = false;
};

/// A zip made with `zip -r x.trx folder/` has every entry under "folder/": strips that prefix
/// when header.json is there and not at the top.
void StripCommonFolder(std::vector<Item>& items);

/// The directory form: header.json and the arrays, in folders at most two deep (dpg/GROUP/),
/// sorted by name.
bool ListDirectory(const std::string& root, const std::string& relative, int depth,
  std::vector<Item>& items, std::string& error);
} // namespace trx
} // namespace dti
