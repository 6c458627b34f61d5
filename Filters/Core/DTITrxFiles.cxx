// DTITrxFiles.cxx: see DTITrxFiles.h.
#include "DTITrxFiles.h"

#include <algorithm>
#include <cstring>
#include <dirent.h>
#include <sys/stat.h>

namespace dti
{
namespace trx
{
void StripCommonFolder(std::vector<Item>& items)
{
  std::string prefix;
  for (const Item& item : items)
    if (item.path == "header.json")
      return;
    else if (item.path.size() > 12 && item.path.compare(item.path.size() - 12, 12, "/header.json") == 0 &&
      std::count(item.path.begin(), item.path.end(), '/') == 1)
      prefix = item.path.substr(0, item.path.size() - 11);
  if (prefix.empty())
    return;
  for (Item& item : items)
    if (item.path.rfind(prefix, 0) == 0)
      item.path = item.path.substr(prefix.size());
}

bool ListDirectory(const std::string& root, const std::string& relative, int depth,
  std::vector<Item>& items, std::string& error)
{
  const std::string dir = relative.empty() ? root : root + "/" + relative;
  DIR* handle = ::opendir(dir.c_str());
  if (!handle)
  {
    error = "cannot list the directory " + dir + ": " + std::strerror(errno);
    return false;
  }
  std::vector<std::string> names;
  while (const dirent* e = ::readdir(handle))
    if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0)
      names.emplace_back(e->d_name);
  ::closedir(handle);
  std::sort(names.begin(), names.end()); // a listing's order is the file system's: fix one
  for (const std::string& name : names)
  {
    const std::string path = relative.empty() ? name : relative + "/" + name;
    struct stat info;
    if (::stat((root + "/" + path).c_str(), &info) != 0)
      continue;
    if (S_ISDIR(info.st_mode))
    {
      if (depth < 2 && !ListDirectory(root, path, depth + 1, items, error))
        return false;
      continue;
    }
    if (!S_ISREG(info.st_mode))
      continue;
    Item item;
    item.path = path;
    item.size = static_cast<std::uint64_t>(info.st_size);
    item.file = root + "/" + path;
    items.push_back(std::move(item));
  }
  return true;
}
} // namespace trx
} // namespace dti
