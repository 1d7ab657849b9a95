#pragma once

#include <string>
#include <string_view>

namespace spindrift {

/// `text` made safe for a terminal: control characters (C0 but tab and newline, DEL, and the
/// C1 controls U+0080-U+009F) and bytes that are not UTF-8 are spelt `\xNN`, and a backslash
/// stays a backslash. Messages quote keys, values and names read from files and the command
/// line; an ESC among them would otherwise reach the user's terminal as an escape sequence.
/// Valid UTF-8 (paths and names in any script) passes unchanged.
///
/// ```cpp
/// printable("bad\x1b[2Jkey");   // "bad\\x1b[2Jkey"
/// printable("Eis\xc3\xa4");     // unchanged: valid UTF-8
/// ```
std::string printable(std::string_view text);

}  // namespace spindrift
