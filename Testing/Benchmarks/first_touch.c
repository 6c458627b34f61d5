/* first_touch.c: what the first write to new memory costs on this machine (docs/spiral-curl.md,
 * "Fresh memory on this VM"). Allocates 112 MB three times, advised to use transparent huge
 * pages (argument 1) or not (0), and times one write per 4 KiB page, then a memset of the
 * touched memory. Not part of the build:
 *   cc -O2 Testing/Benchmarks/first_touch.c -o first_touch && ./first_touch 1 && ./first_touch 0
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char** argv)
{
  const size_t n = (size_t)112 << 20;
  const int huge = argc > 1 ? atoi(argv[1]) : 1;
  for (int round = 0; round < 3; ++round)
  {
    char* p = malloc(n);
    if (!p)
      return 1;
    if (huge)
    {
      const uintptr_t h = (uintptr_t)1 << 21;
      const uintptr_t begin = ((uintptr_t)p + h - 1) & ~(h - 1);
      const uintptr_t end = ((uintptr_t)p + n) & ~(h - 1);
      if (end > begin)
        madvise((void*)begin, end - begin, MADV_HUGEPAGE);
    }
    const double t0 = now();
    for (size_t i = 0; i < n; i += 4096)
      p[i] = 1;
    const double t1 = now();
    memset(p, 2, n);
    const double t2 = now();
    printf("huge pages %d, round %d: first touch %.1f ms (%.2f GB/s), memset afterwards %.1f ms\n",
      huge, round, 1e3 * (t1 - t0), n / (t1 - t0) / 1e9, 1e3 * (t2 - t1));
    free(p);
  }
  return 0;
}
