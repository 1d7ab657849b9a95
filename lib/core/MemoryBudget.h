#pragma once

#include "core/Error.h"

#include <cstdint>
#include <string>
#include <string_view>

namespace spindrift {

/// Bytes this process can still be given: the machine's MemAvailable (/proc/meminfo), less
/// where a cgroup (memory.max less memory.current) or `ulimit -v` allows less. The
/// environment variable SPINDRIFT_MEMORY_LIMIT (bytes, or with a k/M/G/T suffix) caps it
/// further, for trying a case as on a smaller machine.
double availableMemory();

/// "3.2 GB", "870 MB", "12 kB", "7e+21 bytes" (decimal units, three digits).
std::string formatBytes(double bytes);

/// An estimate of what a step will allocate, checked against availableMemory() before it
/// allocates: the kernel's OOM killer gives no message, and a bad_alloc inside a parallel
/// loop cannot be caught. `what` says what is counted ("fluid particles") and `count` how
/// many, `bytes` what they take. Estimates are meant to be within a factor of two or so of
/// the real peak; they refuse only what cannot fit.
struct MemoryEstimate {
    std::string what;
    double count = 0;
    double bytes = 0;

    /// "about 6.4e+19 fluid particles (3.1e+21 bytes)".
    std::string describe() const;
};

/// Throws Error::at(where, key, ...) naming the estimate, the free memory and `advice`
/// when `e.bytes` (or a count past 2^62, which no index type holds) exceeds
/// availableMemory(); otherwise returns. A non-finite estimate counts as too large.
void requireMemory(const MemoryEstimate& e,
                   const SourceLocation& where,
                   std::string_view key,
                   std::string_view advice);

}  // namespace spindrift
