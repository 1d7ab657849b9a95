#pragma once

#include <cstddef>
#include <cstdint>

namespace spindrift {

/// Number of worker threads the parallel loops use: `-threads N` on the command line,
/// else SPINDRIFT_THREADS, else OMP_NUM_THREADS, else the hardware concurrency.
int threadCount();

/// Sets the thread count for every later parallel loop (OpenMP and TBB alike).
void setThreadCount(int n);

/// The most threads a run may ask for: four per hardware thread (at least 4). More only
/// slows every parallel loop down, and tens of thousands exhaust the thread stacks
/// (`-threads 100000` crashed five applications; 10000 ran for minutes). `-threads` above it
/// is an error; SPINDRIFT_THREADS and OMP_NUM_THREADS above it are cut to it.
int maxThreadCount();

/// Calls `f(i)` for every i in [begin, end), each exactly once, split statically over the
/// worker threads. Statically split loops over Z-ordered particles keep each thread on a
/// compact block of memory. `f` must not throw.
template <class F>
void parallelFor(std::int64_t begin, std::int64_t end, F&& f) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = begin; i < end; ++i) {
        f(i);
    }
}

/// As parallelFor, but in chunks handed out on demand: for loops whose iterations differ
/// widely in cost (surface cells, image tiles).
template <class F>
void parallelForDynamic(std::int64_t begin, std::int64_t end, F&& f, std::int64_t chunk = 64) {
#pragma omp parallel for schedule(dynamic, chunk)
    for (std::int64_t i = begin; i < end; ++i) {
        f(i);
    }
}

/// Index of the calling thread inside a parallel loop (0 outside), for thread-local buffers.
int threadIndex();

}  // namespace spindrift
