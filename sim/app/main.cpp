#include <malloc.h>

#include "sim/app/app.h"

int main(int argc, char** argv) {
  // glibc's allocator serves blocks above its mmap threshold (128 KiB at the start, raised only
  // as such blocks are freed) with mmap/munmap, and trims the heap top eagerly: the kernel's
  // per-step buffers then cost a system call pair each. A fixed 64 MiB threshold and 128 MiB
  // trim threshold: run_case3 3.7 s -> 1.2 s of system time, 15.5 s -> 13.2 s of user time
  // (2026-12-23, `/usr/bin/time ofnsim run scenes/benchmark/run_case3.yaml`, two runs each,
  // through the MALLOC_*_THRESHOLD_ environment variables); outputs byte-identical (diff -r).
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  return ofn::app::main_with_args(argc, argv);
}
