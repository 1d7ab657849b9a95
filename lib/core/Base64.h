#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace spindrift {

/// Appends the standard base64 encoding (RFC 4648 section 4, `=` padded, no line breaks) of
/// `size` bytes at `data` to `out`: 4 characters for every 3 bytes, rounded up.
///
/// VTK's XML readers take inline `format="binary"` arrays in this encoding, which, unlike
/// raw bytes, is XML text that any expat parses to the end (issue 14: under expat 2.6's
/// reparse deferral ParaView 5.11 reads no appended block at all, raw or base64).
void appendBase64(std::string& out, const void* data, std::size_t size);

/// The bytes that `text` encodes; throws spindrift::Error on a character outside the
/// alphabet or a length that is not a multiple of 4. For tests and readers of our files.
std::string decodeBase64(std::string_view text);

}  // namespace spindrift
