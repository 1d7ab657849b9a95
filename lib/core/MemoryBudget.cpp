#include "core/MemoryBudget.h"

#include "core/FormatNumber.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <sys/resource.h>

namespace spindrift {

namespace {

constexpr double unlimited = std::numeric_limits<double>::infinity();

/// `MemAvailable:  123456 kB` from /proc/meminfo, in bytes.
double meminfoAvailable() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double value = 0;
    std::string unit;
    while (in >> key >> value) {
        std::getline(in, unit);
        if (key == "MemAvailable:") {
            return value * 1024.0;
        }
    }
    return unlimited;
}

/// One number from a cgroup v2 file ("max" is no limit).
double cgroupValue(const std::string& file) {
    std::ifstream in(file);
    std::string word;
    if (!(in >> word) || word == "max") {
        return unlimited;
    }
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    return end != word.c_str() ? v : unlimited;
}

/// What the process's cgroup (v2) still allows: memory.max less memory.current.
double cgroupAvailable() {
    std::ifstream self("/proc/self/cgroup");
    std::string line;
    while (std::getline(self, line)) {
        if (line.rfind("0::", 0) == 0) {
            const std::string dir = "/sys/fs/cgroup" + line.substr(3);
            const double max = cgroupValue(dir + "/memory.max");
            if (!std::isfinite(max)) {
                return unlimited;
            }
            // An unreadable memory.current counts as nothing used, not as all of it.
            const double used = cgroupValue(dir + "/memory.current");
            return std::max(0.0, max - (std::isfinite(used) ? used : 0.0));
        }
    }
    return unlimited;
}

double addressSpaceAvailable() {
    rlimit r{};
    if (getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) {
        return unlimited;
    }
    return static_cast<double>(r.rlim_cur);
}

/// SPINDRIFT_MEMORY_LIMIT: "2G", "500M", "123456".
double environmentLimit() {
    const char* text = std::getenv("SPINDRIFT_MEMORY_LIMIT");
    if (!text || !*text) {
        return unlimited;
    }
    char* end = nullptr;
    double v = std::strtod(text, &end);
    switch (*end) {
        case 'k':
        case 'K':
            v *= 1e3;
            break;
        case 'm':
        case 'M':
            v *= 1e6;
            break;
        case 'g':
        case 'G':
            v *= 1e9;
            break;
        case 't':
        case 'T':
            v *= 1e12;
            break;
        default:
            break;
    }
    return v > 0 ? v : unlimited;
}

}  // namespace

double availableMemory() {
    return std::min(
        {meminfoAvailable(), cgroupAvailable(), addressSpaceAvailable(), environmentLimit()});
}

std::string formatBytes(double bytes) {
    if (!std::isfinite(bytes) || bytes >= 1e15) {
        return formatNumber("%.2g bytes", bytes);
    }
    const char* units[] = {"bytes", "kB", "MB", "GB", "TB"};
    int u = 0;
    while (u < 4 && bytes >= 1000) {
        bytes /= 1000;
        ++u;
    }
    return formatNumber(u == 0 ? "%.0f" : "%.3g", bytes) + " " + units[u];
}

std::string MemoryEstimate::describe() const {
    return "about " + formatNumber(count < 1e7 ? "%.0f" : "%.2g", count) + " " + what + " (" +
           formatBytes(bytes) + ")";
}

void requireMemory(const MemoryEstimate& e,
                   const SourceLocation& where,
                   std::string_view key,
                   std::string_view advice) {
    const double free = availableMemory();
    const bool countFits = std::isfinite(e.count) && e.count < 4.6e18;  // 2^62
    if (countFits && std::isfinite(e.bytes) && e.bytes <= free) {
        return;
    }
    std::string message = "this needs " + e.describe() + ", more than the " + formatBytes(free) +
                          " of memory free on this machine";
    if (!advice.empty()) {
        message += ": ";
        message += advice;
    }
    throw Error::at(where, key, message);
}

}  // namespace spindrift
