#pragma once

#include "core/Dictionary.h"

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace spindrift {

/// sphDictionary's queries, as OpenFOAM's foamDictionary: the whole dictionary (`entry`
/// absent), the keywords of it or of an entry, or one entry (`key` a path a/b/c or a.b.c),
/// with its key or its value only. Throws Error for a missing entry, or -keywords of a
/// value.
struct DictionaryQuery {
    std::optional<std::string> entry;
    bool valueOnly = false;
    bool keywords = false;

    void print(const Dictionary& d, std::ostream& out) const;
};

/// sphDictionary's edits: sets `set` ("key=value", a path for nested keys) and removes
/// `remove` in `file`, read with its #include lines and $macros kept as written so that only
/// the entries edited change, then rewrites it atomically, after checking that the edited
/// text reads (else the file is left as it was, and the Error says why).
void editDictionaryFile(const std::filesystem::path& file,
                        const std::optional<std::string>& set,
                        const std::optional<std::string>& remove);

}  // namespace spindrift
