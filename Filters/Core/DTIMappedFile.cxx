#include "DTIMappedFile.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <new>

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#define DTI_HAVE_MMAP 1
#endif

namespace dti
{
bool MappedFile::Open(const std::string& path, std::string& error)
{
  this->Close();
#ifdef DTI_HAVE_MMAP
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
  {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  struct stat info;
  if (::fstat(fd, &info) != 0 || S_ISDIR(info.st_mode))
  {
    error = S_ISDIR(info.st_mode) ? path + " is a directory, not a file"
                                  : "cannot stat " + path + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (S_ISREG(info.st_mode))
  {
    this->Length = static_cast<std::size_t>(info.st_size);
    if (this->Length == 0)
    {
      ::close(fd);
      return true;
    }
    void* bytes = ::mmap(nullptr, this->Length, PROT_READ, MAP_PRIVATE, fd, 0);
    if (bytes != MAP_FAILED)
    {
      ::close(fd);
      ::madvise(bytes, this->Length, MADV_SEQUENTIAL);
      this->Bytes = static_cast<const unsigned char*>(bytes);
      this->Mapped = true;
      return true;
    }
  }
  ::close(fd);
#endif
  // No mapping: read the file (pipes, special files, other systems).
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    error = "cannot open " + path;
    return false;
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
  {
    error = "cannot read " + path;
    return false;
  }
  this->Length = bytes.size();
  unsigned char* copy = new (std::nothrow) unsigned char[this->Length ? this->Length : 1];
  if (!copy)
  {
    error = "not enough memory to read " + path;
    this->Length = 0;
    return false;
  }
  std::memcpy(copy, bytes.data(), this->Length);
  this->Bytes = copy;
  this->Mapped = false;
  return true;
}

void MappedFile::Close()
{
#ifdef DTI_HAVE_MMAP
  if (this->Mapped && this->Bytes)
    ::munmap(const_cast<unsigned char*>(this->Bytes), this->Length);
  else
#endif
    delete[] this->Bytes;
  this->Bytes = nullptr;
  this->Length = 0;
  this->Mapped = false;
}
} // namespace dti
