#include "DTIMemoryBudget.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace dti
{
namespace
{
constexpr std::uint64_t kMiB = 1024ull * 1024ull;
constexpr double kShare = 0.8;

// A "Key:   123 kB" line of a /proc file, in bytes; 0 when absent.
std::uint64_t ProcKilobytes(const char* file, const std::string& key)
{
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
  {
    if (line.compare(0, key.size(), key) == 0)
    {
      std::istringstream fields(line.substr(key.size()));
      std::uint64_t kb = 0;
      fields >> kb;
      return kb * 1024ull;
    }
  }
  return 0;
}

std::uint64_t OverrideBytes()
{
  const char* text = std::getenv("DTIFIBERS_MEMORY_LIMIT_MB");
  if (!text || !*text)
    return 0;
  char* end = nullptr;
  const double mib = std::strtod(text, &end);
  if (end == text || !std::isfinite(mib) || mib <= 0)
    return 0;
  return static_cast<std::uint64_t>(std::min(mib, 1e12)) * kMiB;
}
} // namespace

std::uint64_t MemoryBudget()
{
  if (const std::uint64_t forced = OverrideBytes())
    return forced;
  std::uint64_t budget = UINT64_MAX;
  if (const std::uint64_t available = ProcKilobytes("/proc/meminfo", "MemAvailable:"))
    budget = static_cast<std::uint64_t>(kShare * static_cast<double>(available));
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
  {
    const std::uint64_t used = ProcKilobytes("/proc/self/status", "VmSize:");
    const std::uint64_t cap = static_cast<std::uint64_t>(limit.rlim_cur);
    const std::uint64_t room = cap > used ? cap - used : 0;
    budget = std::min(budget, static_cast<std::uint64_t>(kShare * static_cast<double>(room)));
  }
  if (budget == UINT64_MAX) // no /proc (not Linux): no bound of our own
    return budget;
  return std::max<std::uint64_t>(budget, 64 * kMiB);
}

std::string FormatBytes(double bytes)
{
  char text[64];
  if (bytes >= 1024.0 * kMiB)
    std::snprintf(text, sizeof(text), "%.1f GiB", bytes / (1024.0 * kMiB));
  else if (bytes >= kMiB)
    std::snprintf(text, sizeof(text), "%.1f MiB", bytes / kMiB);
  else
    std::snprintf(text, sizeof(text), "%.0f bytes", bytes);
  return text;
}

bool FitsMemoryBudget(double bytes, const std::string& what, std::string& why)
{
  const std::uint64_t budget = MemoryBudget();
  if (std::isfinite(bytes) && bytes <= static_cast<double>(budget))
    return true;
  why = what + " needs about " + (std::isfinite(bytes) ? FormatBytes(bytes) : "unbounded memory") +
    " but " + FormatBytes(static_cast<double>(budget)) +
    " is available to it (80% of the free memory or of the address-space limit; set the "
    "environment variable DTIFIBERS_MEMORY_LIMIT_MB to change the budget)";
  return false;
}
} // namespace dti
