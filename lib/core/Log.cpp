#include "core/Log.h"

#include "BuildInfo.h"
#include "core/Args.h"
#include "core/Parallel.h"
#include "core/PrintableText.h"
#include "core/Types.h"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <unistd.h>

namespace spindrift {

namespace {

std::string hostName() {
    char buffer[256] = {};
    if (gethostname(buffer, sizeof buffer - 1) != 0) {
        return "unknown";
    }
    return buffer;
}

std::string localDate() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    localtime_r(&now, &tm);
    char buffer[64];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S", &tm);
    return buffer;
}

}  // namespace

Log::Log(const Args& args)
    : application_(args.application())
    , out_(&std::cout)
    , err_(&std::cerr)
    , start_(std::chrono::steady_clock::now()) {
    nodes_.push_back({"total", 0, 0.0, 1, {}});
    if (!args.banner()) {
        return;
    }
    std::error_code ec;
    std::filesystem::path casePath = std::filesystem::absolute(args.casePath(), ec);
    casePath = casePath.lexically_normal();
    std::string caseText = casePath.string();
    if (caseText.size() > 1 && caseText.back() == '/') {
        caseText.pop_back();
    }
    std::ostringstream s;
    s << versionLine(application_) << "\n"
      << "Exec    : " << args.commandLineString() << "\n"
      << "Case    : " << caseText << "\n"
      << "Date    : " << localDate() << "\n"
      << "Host    : " << hostName() << "\n"
      << "PID     : " << getpid() << "\n"
      << "Threads : " << threadCount() << "\n";
    *out_ << printable(s.str()) << std::endl;
}

Log::Log(std::string application, std::ostream& out, std::ostream& err)
    : application_(std::move(application))
    , out_(&out)
    , err_(&err)
    , start_(std::chrono::steady_clock::now()) {
    nodes_.push_back({"total", 0, 0.0, 1, {}});
}

Log::~Log() = default;

std::string Log::versionLine(std::string_view application) {
    return std::string(application) + "  Spindrift " + build::version + " (git " +
           build::gitCommit + ", " + build::buildType + ", " +
           (sizeof(Real) == sizeof(double) ? "double" : "float") + ")";
}

void Log::line(std::ostream& os, const std::string& text) {
    std::lock_guard lock(mutex_);
    os << printable(text) << '\n';
    os.flush();
}

Log::Timer::Timer(Log* log, std::size_t node)
    : log_(log), node_(node), start_(std::chrono::steady_clock::now()) {}

Log::Timer::Timer(Timer&& other) noexcept
    : log_(other.log_), node_(other.node_), start_(other.start_) {
    other.log_ = nullptr;
}

Log::Timer::~Timer() {
    stop();
}

void Log::Timer::stop() {
    if (log_) {
        const std::chrono::duration<double> d = std::chrono::steady_clock::now() - start_;
        log_->stopTimer(node_, d.count());
        log_ = nullptr;
    }
}

Log::Timer Log::timer(std::string_view name) {
    std::lock_guard lock(mutex_);
    const std::size_t parent = running_.empty() ? 0 : running_.back();
    std::size_t node = 0;
    for (std::size_t child : nodes_[parent].children) {
        if (nodes_[child].name == name) {
            node = child;
        }
    }
    if (node == 0) {
        node = nodes_.size();
        nodes_.push_back({std::string(name), parent, 0.0, 0, {}});
        nodes_[parent].children.push_back(node);
    }
    running_.push_back(node);
    return Timer(this, node);
}

void Log::stopTimer(std::size_t node, double seconds) {
    std::lock_guard lock(mutex_);
    nodes_[node].seconds += seconds;
    nodes_[node].calls += 1;
    // Timers end in the reverse order of their start (they are scoped), but a moved or
    // explicitly stopped one may end early: drop it wherever it is in the stack.
    for (std::size_t i = running_.size(); i-- > 0;) {
        if (running_[i] == node) {
            running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(i));
            break;
        }
    }
}

double Log::elapsed() const {
    const std::chrono::duration<double> d = std::chrono::steady_clock::now() - start_;
    return d.count();
}

std::string Log::timingReport() const {
    const double total = elapsed();
    std::ostringstream s;
    s << std::left << std::setw(36) << "Timing (wall clock)" << std::right << std::setw(11)
      << "seconds" << std::setw(9) << "share" << std::setw(10) << "calls"
      << "\n";
    auto write = [&](auto&& self, std::size_t n, int depth) -> void {
        const Node& node = nodes_[n];
        const double seconds = n == 0 ? total : node.seconds;
        char share[32];
        std::snprintf(share, sizeof share, "%.1f%%", total > 0 ? 100.0 * seconds / total : 0.0);
        char secs[32];
        std::snprintf(secs, sizeof secs, "%.3f", seconds);
        std::string name = std::string(2 + 2 * static_cast<std::size_t>(depth), ' ') + node.name;
        s << std::left << std::setw(36) << name << std::right << std::setw(11) << secs
          << std::setw(9) << share << std::setw(10) << node.calls << "\n";
        for (std::size_t c : node.children) {
            self(self, c, depth + 1);
        }
    };
    write(write, 0, 0);
    return s.str();
}

void Log::end() {
    if (ended_) {
        return;
    }
    ended_ = true;
    std::ostringstream s;
    s << "\n" << timingReport() << "\n";
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.3g", elapsed());
    s << "End (" << wall << " s";
    if (warnings_ > 0) {
        s << ", " << warnings_ << (warnings_ == 1 ? " warning" : " warnings");
    }
    s << ")";
    line(*out_, s.str());
}

}  // namespace spindrift
