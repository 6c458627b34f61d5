// BenchTrx.cxx: how fast dti::ReadTrx reads a stored-entry .trx from the page cache, against
// reading the same file with read(2) into a small buffer (what `cat file > /dev/null` does).
//
//   BenchTrx [vertices (default 10000000)] [points a streamline (100)] [rounds (5)]
//
// Writes /tmp/benchtrx.trx with dti::WriteTrx (float32 positions, uint32 offsets, one float32
// dpv), reads it once to bring it into the page cache, then times, best of `rounds` and
// interleaved: read(2) of the whole file; read(2) into fresh memory; ReadTrx (mapping, one copy into the output columns,
// finiteness check of the positions). Prints MB/s (10^6 bytes of file a second) and the peak
// resident memory of a ReadTrx against its output's size.
#include "DTIMemory.h"
#include "DTITractogram.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
    .count();
}

double ReadAll(const std::string& path)
{
  std::vector<char> buffer(128 * 1024); // cat's buffer size on coreutils 9
  const int fd = ::open(path.c_str(), O_RDONLY);
  const double start = Now();
  while (::read(fd, buffer.data(), buffer.size()) > 0)
  {
  }
  const double seconds = Now() - start;
  ::close(fd);
  return seconds;
}

// read(2) of the whole file into fresh memory (a GrowMemory block, as the reader's output):
// the floor for any reader whose output is in memory (the first touch of the pages included).
double ReadFresh(const std::string& path, std::size_t size)
{
  const int fd = ::open(path.c_str(), O_RDONLY);
  const double start = Now();
  void* block = dti::GrowMemory(nullptr, size);
  std::size_t done = 0;
  while (done < size)
  {
    const ssize_t got = ::read(fd, static_cast<char*>(block) + done, size - done);
    if (got <= 0)
      break;
    done += static_cast<std::size_t>(got);
  }
  const double seconds = Now() - start;
  dti::FreeMemory(block);
  ::close(fd);
  return seconds;
}

long PeakKiB()
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0)
      return std::atol(line.c_str() + 6);
  return -1;
}

void ResetPeak()
{
  std::ofstream("/proc/self/clear_refs") << "5";
}
} // namespace

int main(int argc, char** argv)
{
  const std::size_t vertices = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10000000;
  const std::size_t per = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 100;
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 5;
  const std::string path = "/tmp/benchtrx.trx";
  {
    dti::Tractogram t;
    t.positions.components = 3;
    t.positions.bytes.ReserveExactly(vertices * 12);
    t.positions.bytes.Resize(vertices * 12);
    float* p = t.positions.As<float>();
    for (std::size_t i = 0; i < 3 * vertices; ++i)
      p[i] = static_cast<float>((i * 2654435761u) % 200000) * 0.001f - 100.0f;
    for (std::size_t v = 0; v <= vertices; v += per)
      t.offsets.Push(v);
    if (t.offsets[t.offsets.Size() - 1] != vertices)
      t.offsets.Push(vertices);
    t.pointData.emplace_back();
    dti::TractArray& fa = t.pointData.back();
    fa.name = "fa";
    fa.bytes.ReserveExactly(vertices * 4);
    fa.bytes.Resize(vertices * 4);
    std::fill(fa.As<float>(), fa.As<float>() + vertices, 0.5f);
    std::string error;
    if (!dti::WriteTrx(path, t, error))
    {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
  }
  struct stat info;
  ::stat(path.c_str(), &info);
  const double mb = info.st_size / 1e6;
  ReadAll(path); // into the page cache
  double bestCat = 1e30, bestFresh = 1e30, bestTrx = 1e30;
  long peak = 0;
  std::size_t output = 0;
  for (int r = 0; r < rounds; ++r)
  {
    bestCat = std::min(bestCat, ReadAll(path));
    bestFresh = std::min(bestFresh, ReadFresh(path, static_cast<std::size_t>(info.st_size)));
    ResetPeak();
    const long before = PeakKiB();
    dti::Tractogram t;
    std::string error;
    const double start = Now();
    if (!dti::ReadTrx(path, t, error))
    {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    bestTrx = std::min(bestTrx, Now() - start);
    peak = std::max(peak, PeakKiB() - before);
    output = t.positions.bytes.Size() + t.offsets.Size() * 8 + t.pointData[0].bytes.Size();
  }
  std::printf("file %s: %.1f MB, %zu vertices, %zu points a streamline\n", path.c_str(), mb,
    vertices, per);
  std::printf("read(2), 128 KiB buffer (cat): %8.1f MB/s (%.3f s)\n", mb / bestCat, bestCat);
  std::printf("read(2) into fresh memory:       %8.1f MB/s (%.3f s)\n", mb / bestFresh, bestFresh);
  std::printf("dti::ReadTrx:                  %8.1f MB/s (%.3f s), %.2fx cat's time\n",
    mb / bestTrx, bestTrx, bestTrx / bestCat);
  std::printf("                               %.2fx the time of read(2) into fresh memory\n",
    bestTrx / bestFresh);
  std::printf("peak resident growth %.1f MB for an output of %.1f MB (mapping pages included)\n",
    peak * 1024 / 1e6, output / 1e6);
  std::remove(path.c_str());
  return 0;
}
