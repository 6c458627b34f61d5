#include "DTITractogram.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sys/stat.h>

namespace dti
{
std::size_t SizeOf(TractValueType type)
{
  switch (type)
  {
    case TractValueType::Int8:
    case TractValueType::UInt8:
      return 1;
    case TractValueType::Int16:
    case TractValueType::UInt16:
      return 2;
    case TractValueType::Int32:
    case TractValueType::UInt32:
    case TractValueType::Float32:
      return 4;
    case TractValueType::Int64:
    case TractValueType::UInt64:
    case TractValueType::Float64:
      return 8;
  }
  return 0;
}

std::string TractogramFormatOf(const std::string& path)
{
  struct stat info;
  // A directory with a header.json is a .trx whatever its name; another directory is named by
  // its extension, so that opening it says it is a directory.
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
  {
    std::ifstream header(path + "/header.json");
    if (header)
      return "trx";
  }
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return "";
  std::string extension = path.substr(dot + 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == "tck" || extension == "trk" || extension == "trx")
    return extension;
  return "";
}
} // namespace dti
