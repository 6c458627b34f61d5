/* read_fresh.c: the floor of any reader that returns the points as an array of its own: the
 * file read() (from the page cache) into fresh memory of `extra` + the file's size, allocated as
 * the plugin's columns are (an anonymous mapping aligned to 2 MiB, MADV_HUGEPAGE: DTIMemory.cxx),
 * each page touched for the first time by the read. Prints "SECONDS s". Used by
 * tractogram_io.py beside the readers: on a VM, the first touch of fresh memory (the kernel
 * zeroing pages, the hypervisor backing them) can be slower than the page cache itself.
 *
 *   cc -O2 read_fresh.c -o read_fresh && ./read_fresh FILE [EXTRA_BYTES]
 */
#define _GNU_SOURCE
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    fprintf(stderr, "usage: %s FILE [EXTRA_BYTES]\n", argv[0]);
    return 2;
  }
  const int fd = open(argv[1], O_RDONLY);
  struct stat info;
  if (fd < 0 || fstat(fd, &info) != 0)
  {
    perror(argv[1]);
    return 1;
  }
  const size_t extra = argc > 2 ? strtoull(argv[2], NULL, 10) : 0;
  const size_t size = (size_t)info.st_size, huge = (size_t)2 << 20;
  const double start = now();
  char* raw = mmap(NULL, size + extra + huge, PROT_READ | PROT_WRITE,
    MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED)
  {
    perror("mmap");
    return 1;
  }
  char* base = (char*)(((uintptr_t)raw + huge - 1) & ~(uintptr_t)(huge - 1));
  madvise(base, size + extra, MADV_HUGEPAGE);
  size_t done = 0;
  while (done < size)
  {
    const ssize_t got = read(fd, base + done, size - done > (1 << 20) ? (1 << 20) : size - done);
    if (got <= 0)
    {
      perror("read");
      return 1;
    }
    done += (size_t)got;
  }
  for (size_t i = 0; i < extra; i += 4096)
    base[size + i] = 1; /* the rest of the output (connectivity, offsets): touched once */
  printf("SECONDS %.6f\n", now() - start);
  return base[size / 2] == 42 ? 3 : 0; /* keep the read */
}
