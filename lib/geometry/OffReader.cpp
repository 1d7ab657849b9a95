#include "geometry/OffReader.h"

#include "core/Error.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace spindrift::geometry {

namespace {

/// The file's data lines, comments and blank lines dropped, each with its line number.
class OffLines {
public:
    explicit OffLines(const std::filesystem::path& file) : file_(file.string()) {
        std::ifstream in(file, std::ios::binary);
        if (!in) {
            fail(0, "cannot open the file");
        }
        std::string line;
        int number = 0;
        while (std::getline(in, line)) {
            ++number;
            if (const std::size_t hash = line.find('#'); hash != std::string::npos) {
                line.resize(hash);
            }
            if (line.find_first_not_of(" \t\r\n") != std::string::npos) {
                lines_.push_back({number, line});
            }
        }
    }

    bool done() const { return next_ >= lines_.size(); }
    std::size_t left() const { return lines_.size() - next_; }

    /// The words of the next data line; `what` names it when the file ends before it.
    std::vector<std::string_view> words(const char* what) {
        if (done()) {
            fail(lines_.empty() ? 0 : lines_.back().number,
                 std::string("the file ends before ") + what);
        }
        current_ = lines_[next_++].number;
        std::vector<std::string_view> out;
        std::string_view text = lines_[next_ - 1].text;
        std::size_t at = 0;
        while ((at = text.find_first_not_of(" \t\r", at)) != std::string_view::npos) {
            const std::size_t end = text.find_first_of(" \t\r", at);
            out.push_back(text.substr(at, end == std::string_view::npos ? end : end - at));
            at = end;
        }
        return out;
    }

    /// The next line back, for a header that turns out to be the counts.
    void unread() { --next_; }

    template <class T>
    T number(std::string_view word, const char* what) const {
        T v{};
        const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
        if (ec != std::errc() || end != word.data() + word.size()) {
            fail(current_, std::string("expected ") + what + ", found '" + std::string(word) + "'");
        }
        return v;
    }

    [[noreturn]] void fail(int line, const std::string& message) const {
        throw Error::at({file_, line}, "", "cannot read OFF: " + message);
    }
    int line() const { return current_; }

private:
    struct Line {
        int number;
        std::string text;
    };
    std::string file_;
    std::vector<Line> lines_;
    std::size_t next_ = 0;
    int current_ = 0;
};

}  // namespace

TriangleMesh readOff(const std::filesystem::path& file) {
    OffLines in(file);
    auto first = in.words("the header");
    const std::string_view head = first.front();
    if (head.size() >= 3 && head.substr(head.size() - 3) == "OFF") {
        first.erase(first.begin());
        if (first.empty()) {
            first = in.words("the counts");
        }
    }
    if (first.size() < 2) {
        in.fail(in.line(), "expected the counts of vertices, faces and edges");
    }
    const long vertices = in.number<long>(first[0], "a vertex count");
    const long faces = in.number<long>(first[1], "a face count");
    // One line per vertex and per face: a count the file cannot hold is refused before
    // anything is allocated for it.
    if (vertices < 0 || faces < 0 || std::size_t(vertices) + std::size_t(faces) > in.left()) {
        in.fail(in.line(), std::to_string(vertices) + " vertices and " + std::to_string(faces) +
                               " faces, but only " + std::to_string(in.left()) +
                               " lines are left in the file");
    }
    TriangleMesh mesh;
    mesh.vertices.reserve(std::size_t(vertices));
    for (long v = 0; v < vertices; ++v) {
        const auto w = in.words("every vertex");
        if (w.size() < 3) {
            in.fail(in.line(),
                    "expected a vertex x y z, found " + std::to_string(w.size()) + " numbers");
        }
        mesh.vertices.emplace_back(in.number<float>(w[0], "a coordinate"),
                                   in.number<float>(w[1], "a coordinate"),
                                   in.number<float>(w[2], "a coordinate"));
    }
    std::vector<int> index;  // one face's corners, reused
    for (long f = 0; f < faces; ++f) {
        const auto w = in.words("every face");
        const long corners = in.number<long>(w[0], "a corner count");
        if (corners < 0 || std::size_t(corners) + 1 > w.size()) {
            in.fail(in.line(), "a face of " + std::string(w[0]) + " corners lists " +
                                   std::to_string(w.size() - 1) + " numbers");
        }
        index.resize(static_cast<std::size_t>(corners));
        for (long c = 0; c < corners; ++c) {
            const long i = in.number<long>(w[std::size_t(c) + 1], "a vertex index");
            if (i < 0 || i >= vertices) {
                in.fail(in.line(), "vertex index " + std::to_string(i) + " of " +
                                       std::to_string(vertices) + " vertices");
            }
            index[std::size_t(c)] = static_cast<int>(i);
        }
        for (long c = 2; c < corners; ++c) {  // points and edges bound nothing
            mesh.triangles.push_back({index[0], index[std::size_t(c) - 1], index[std::size_t(c)]});
        }
    }
    return mesh;
}

}  // namespace spindrift::geometry
