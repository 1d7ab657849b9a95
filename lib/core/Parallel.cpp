#include "core/Parallel.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <omp.h>
#include <string>
#include <thread>

namespace spindrift {

namespace {

int hardwareThreads() {
    const unsigned hw = std::thread::hardware_concurrency();
    return hw > 0 ? static_cast<int>(hw) : 1;
}

int threadsFromEnvironment() {
    for (const char* name : {"SPINDRIFT_THREADS", "OMP_NUM_THREADS"}) {
        if (const char* value = std::getenv(name)) {
            char* end = nullptr;
            long n = std::strtol(value, &end, 10);
            if (end != value && n > 0) {
                return static_cast<int>(std::min<long>(n, maxThreadCount()));
            }
        }
    }
    return hardwareThreads();
}

int& currentThreads() {
    static int n = [] {
        int t = threadsFromEnvironment();
        omp_set_num_threads(t);
        return t;
    }();
    return n;
}

// TBB (used by OpenVDB and Embree) follows the same limit.
std::unique_ptr<tbb::global_control>& tbbLimit() {
    static std::unique_ptr<tbb::global_control> control;
    return control;
}

}  // namespace

int threadCount() {
    return currentThreads();
}

int maxThreadCount() {
    return std::max(4, 4 * hardwareThreads());
}

void setThreadCount(int n) {
    if (n < 1) {
        n = 1;
    }
    currentThreads() = n;
    omp_set_num_threads(n);
    tbbLimit() = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                       static_cast<std::size_t>(n));
}

int threadIndex() {
    return omp_get_thread_num();
}

}  // namespace spindrift
