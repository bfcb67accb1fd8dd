#pragma once
// The allocator's settings for loops that allocate the same large buffers again and again (a
// replan's BEV layers and their prefix sums, an observation's volume). glibc serves blocks of
// 128 KiB and more by mmap and gives them back to the kernel when freed, and trims the heap's
// free top beyond 128 KiB: every replan then faults its fresh pages in again. Measured with perf
// on the closed-loop benchmark (Bbox GT, 10 Hz): a quarter of the time in page faults, most under
// the prefix sums' first writes and memset; with freed memory kept for reuse the planning stage
// fell from 7.8 to 1.1 ms per replan. See README, "Closed-loop speed".

namespace occloop {

inline constexpr long kMmapThresholdBytes = 32L << 20;   // glibc's largest: blocks below come from the heap
inline constexpr long kTrimThresholdBytes = 256L << 20;  // free heap top kept before giving it back

// Keeps freed memory for reuse (the thresholds above) unless the environment sets
// OCCLOOP_SYSTEM_MALLOC=1 (glibc's defaults, e.g. to measure the difference). Called once at the
// start of a program; a no-op where the C library is not glibc. Returns whether both were set.
bool keepFreedMemoryForReuse();

}  // namespace occloop
