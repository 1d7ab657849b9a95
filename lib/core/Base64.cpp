#include "core/Base64.h"

#include "core/Error.h"

#include <array>
#include <cstdint>

namespace spindrift {

namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

constexpr std::array<std::int8_t, 256> decodeTable() {
    std::array<std::int8_t, 256> t{};
    t.fill(-1);
    for (int i = 0; i < 64; ++i) {
        t[static_cast<unsigned char>(kAlphabet[i])] = static_cast<std::int8_t>(i);
    }
    return t;
}

}  // namespace

void appendBase64(std::string& out, const void* data, std::size_t size) {
    const auto* in = static_cast<const unsigned char*>(data);
    const std::size_t start = out.size();
    out.resize(start + (size + 2) / 3 * 4);
    char* dst = out.data() + start;
    std::size_t i = 0;
    // Whole groups first: the hot loop of every .vtp written, no branch per byte.
    for (; i + 3 <= size; i += 3, dst += 4) {
        const std::uint32_t v = (std::uint32_t{in[i]} << 16) | (std::uint32_t{in[i + 1]} << 8) |
                                std::uint32_t{in[i + 2]};
        dst[0] = kAlphabet[(v >> 18) & 63];
        dst[1] = kAlphabet[(v >> 12) & 63];
        dst[2] = kAlphabet[(v >> 6) & 63];
        dst[3] = kAlphabet[v & 63];
    }
    if (const std::size_t rest = size - i; rest > 0) {
        std::uint32_t v = std::uint32_t{in[i]} << 16;
        if (rest == 2) {
            v |= std::uint32_t{in[i + 1]} << 8;
        }
        dst[0] = kAlphabet[(v >> 18) & 63];
        dst[1] = kAlphabet[(v >> 12) & 63];
        dst[2] = rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
        dst[3] = '=';
    }
}

std::string decodeBase64(std::string_view text) {
    static constexpr auto table = decodeTable();
    if (text.size() % 4 != 0) {
        throw Error("base64: expected a multiple of 4 characters, found " +
                    std::to_string(text.size()));
    }
    std::string out;
    out.reserve(text.size() / 4 * 3);
    for (std::size_t i = 0; i < text.size(); i += 4) {
        std::uint32_t v = 0;
        int pad = 0;
        for (std::size_t k = 0; k < 4; ++k) {
            const char c = text[i + k];
            const bool last = i + 4 == text.size();
            if (c == '=' && last && k >= 2 && (k == 3 || text[i + 3] == '=')) {
                ++pad;
                v <<= 6;
                continue;
            }
            const std::int8_t d = table[static_cast<unsigned char>(c)];
            if (d < 0 || pad > 0) {
                throw Error("base64: unexpected character '" + std::string(1, c) + "' at offset " +
                            std::to_string(i + k));
            }
            v = (v << 6) | static_cast<std::uint32_t>(d);
        }
        out += static_cast<char>((v >> 16) & 255);
        if (pad < 2) {
            out += static_cast<char>((v >> 8) & 255);
        }
        if (pad < 1) {
            out += static_cast<char>(v & 255);
        }
    }
    return out;
}

}  // namespace spindrift
