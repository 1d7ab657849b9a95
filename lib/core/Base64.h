#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace spindrift {

/// Appends the standard base64 encoding (RFC 4648 section 4, `=` padded, no line breaks) of
/// `size` bytes at `data` to `out`: 4 characters for every 3 bytes, rounded up.
///
/// VTK's XML readers take appended or inline data in this encoding, and unlike raw bytes
/// it is valid XML text, which any expat parses (issue 14: expat 2.6's reparse deferral
/// makes ParaView 5.11 fail on raw appended blocks).
void appendBase64(std::string& out, const void* data, std::size_t size);

/// The bytes that `text` encodes; throws spindrift::Error on a character outside the
/// alphabet or a length that is not a multiple of 4. For tests and readers of our files.
std::string decodeBase64(std::string_view text);

}  // namespace spindrift
