#pragma once

#include <algorithm>
#include <filesystem>
#include <string>

namespace spindrift::geometry {

/// `file`'s extension in lower case (".ply" for "Tank.PLY"): how the mesh readers and
/// writers pick a format.
inline std::string lowerExtension(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

}  // namespace spindrift::geometry
