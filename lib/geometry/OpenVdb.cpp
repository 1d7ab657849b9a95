#include "geometry/OpenVdb.h"

#include "core/AtomicFile.h"
#include "core/Error.h"

#include <openvdb/io/DelayedLoadMetadata.h>
#include <openvdb/io/GridDescriptor.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <limits>
#include <mutex>
#include <new>
#include <vector>

namespace spindrift::vdb {

namespace fs = std::filesystem;

namespace {

/// Walks the parts of a .vdb file that tell OpenVDB how much to allocate or read (string
/// lengths, metadata sizes, grid offsets, the root node's tile and child counts, and in
/// float trees every node's masks and value blocks) and checks each against the bytes the
/// file has and the values the node holds, before OpenVDB reads it: OpenVDB takes them as
/// given, so that a corrupt length made it allocate gigabytes (a 1.4 GB grid name, a 7e18
/// byte block), loop for billions of root tiles, or read a raw block past its node's buffer.
/// Reads file format versions 222 to 224 (OpenVDB 3 to 12), with grid offsets, as io::File
/// writes them.
class VdbScan {
public:
    explicit VdbScan(const fs::path& file) : file_(file), in_(file, std::ios::binary) {
        std::error_code ec;
        size_ = fs::file_size(file, ec);
        if (!in_ || ec) {
            fail("cannot open the file");
        }
    }

    /// Checks the header and every grid's descriptor, metadata, transform and root node;
    /// a grid named `floatGrid` must be a float grid (its absence is the caller's error).
    void run(const std::string& floatGrid) {
        if (read<std::int64_t>("the header") != openvdb::OPENVDB_MAGIC) {
            fail("not a VDB file (no magic number)");
        }
        version_ = read<std::uint32_t>("the header");
        if (version_ < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION ||
            version_ > openvdb::OPENVDB_FILE_VERSION_MULTIPASS_IO) {
            fail("file format version " + std::to_string(version_) + ", expected " +
                 std::to_string(openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION) + " to " +
                 std::to_string(openvdb::OPENVDB_FILE_VERSION_MULTIPASS_IO));
        }
        library_.first = read<std::uint32_t>("the header");
        library_.second = read<std::uint32_t>("the header");
        if (read<char>("the header") == 0) {
            fail("no grid offsets (a stream, not a file io::File writes)");
        }
        char uuid[36];
        if (!in_.read(uuid, sizeof uuid)) {
            fail("truncated in the header");
        }
        for (int i = 0; i < 36; ++i) {
            const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
            if (dash ? uuid[i] != '-' : !std::isxdigit(static_cast<unsigned char>(uuid[i]))) {
                fail("the header's UUID is not one");
            }
        }
        metadata("the file metadata");
        const auto grids = read<std::int32_t>("the grid count");
        if (grids < 0) {
            fail("grid count " + std::to_string(grids));
        }
        for (std::int32_t g = 0; g < grids; ++g) {
            const std::string unique = string("a grid name");
            const std::string type = string("a grid type");
            const std::string name = openvdb::io::GridDescriptor::stripSuffix(unique);
            const bool instance = !string("a grid's parent").empty();
            const auto gridPos = read<std::int64_t>("a grid's offsets");
            const auto blockPos = read<std::int64_t>("a grid's offsets");
            const auto endPos = read<std::int64_t>("a grid's offsets");
            // Each descriptor leads to the next one through its endPos: they must go forward,
            // or OpenVDB reads the same one as often as the count says.
            const std::int64_t here = in_.tellg();
            if (!(here <= gridPos && gridPos <= blockPos && blockPos <= endPos &&
                  std::uint64_t(endPos) <= size_)) {
                fail("grid '" + name + "': offsets " + std::to_string(gridPos) + ", " +
                     std::to_string(blockPos) + ", " + std::to_string(endPos) +
                     " do not lie in order within the file's " + std::to_string(size_) + " bytes");
            }
            const bool isFloat = type == openvdb::FloatGrid::gridType() ||
                                 type == openvdb::FloatGrid::gridType() + "_HalfFloat";
            if (name == floatGrid || unique == floatGrid) {
                if (!isFloat) {
                    fail("grid '" + name + "': expected a float grid, found " + type);
                }
            }
            in_.seekg(gridPos);
            grid(name, isFloat && !instance, type != openvdb::FloatGrid::gridType(), blockPos,
                 endPos);
            in_.seekg(endPos);
        }
    }

private:
    [[noreturn]] void fail(const std::string& what) const {
        throw Error(file_.string() + ": cannot read OpenVDB file: " + what);
    }

    template <class T>
    T read(const std::string& where) {
        T value{};
        if (!in_.read(reinterpret_cast<char*>(&value), sizeof value)) {
            fail("truncated in " + where);
        }
        return value;
    }

    std::uint64_t left() {
        const std::int64_t at = in_.tellg();
        return at >= 0 && std::uint64_t(at) <= size_ ? size_ - std::uint64_t(at) : 0;
    }

    /// A length-prefixed string, as openvdb::readString reads it.
    std::string string(const std::string& what) {
        const auto n = read<std::uint32_t>(what);
        if (n > left()) {
            fail(what + ": a string of " + std::to_string(n) + " bytes, but only " +
                 std::to_string(left()) + " are left in the file");
        }
        std::string s(n, '\0');
        if (n > 0 && !in_.read(s.data(), n)) {
            fail("truncated in " + what);
        }
        return s;
    }

    /// A MetaMap: count, then name, type name and sized value each.
    void metadata(const std::string& where) {
        const auto count = read<std::uint32_t>(where);
        // Each entry takes at least its three 4-byte sizes.
        if (count > left() / 12) {
            fail(where + ": " + std::to_string(count) + " entries, more than the file holds");
        }
        for (std::uint32_t i = 0; i < count; ++i) {
            const std::string name = string(where);
            const std::string type = string(where);
            const auto bytes = read<std::uint32_t>(where);
            if (bytes > left()) {
                fail(where + ": '" + name + "' has " + std::to_string(bytes) + " bytes, but only " +
                     std::to_string(left()) + " are left in the file");
            }
            const std::int64_t start = in_.tellg();
            if (type == openvdb::io::DelayedLoadMetadata::staticTypeName()) {
                delayedLoad(where, bytes);
            } else if (openvdb::Metadata::isRegisteredType(type)) {
                // A fixed-size type (size() > 0 when empty) reads its own size whatever the
                // file says: the two must agree, or OpenVDB's reading and this walk part ways.
                const auto fixed = openvdb::Metadata::createMetadata(type)->size();
                if (fixed > 0 && bytes != fixed) {
                    fail(where + ": '" + name + "' of type " + type + " has " +
                         std::to_string(bytes) + " bytes, expected " + std::to_string(fixed));
                }
            }
            in_.seekg(start + bytes);
        }
    }

    /// The value of OpenVDB's `file_delayed_load` metadata (io/DelayedLoadMetadata.cc): a
    /// leaf count that sizes two arrays, each stored raw or as a sized compressed block.
    void delayedLoad(const std::string& where, std::uint32_t bytes) {
        if (bytes == 0) {
            return;
        }
        const std::string what = where + ": file_delayed_load";
        const auto count = read<std::uint32_t>(what);
        // One entry per leaf node, and each leaf stores at least its 64-byte value mask.
        if (count > size_ / 64) {
            fail(what + ": " + std::to_string(count) + " leaf nodes, more than the file holds");
        }
        std::uint64_t used = 8;
        const auto masks = read<std::uint32_t>(what);
        used += masks > 0 ? masks : count;
        if (used + 4 > bytes) {
            fail(what + ": needs more than its " + std::to_string(bytes) + " bytes");
        }
        in_.seekg(std::int64_t(used - 8), std::ios::cur);
        const auto sizes = read<std::uint32_t>(what);
        used += 4;
        if (sizes != std::numeric_limits<std::uint32_t>::max()) {
            used += sizes > 0 ? std::uint64_t(sizes) : 8 * std::uint64_t(count);
        }
        if (used > bytes) {
            fail(what + ": needs more than its " + std::to_string(bytes) + " bytes");
        }
    }

    /// A grid at its gridPos: compression flags, metadata, transform, then (for a float tree
    /// that is not an instance) the root node's counts.
    void grid(const std::string& name,
              bool floatTree,
              bool half,
              std::int64_t blockPos,
              std::int64_t endPos) {
        const std::string where = "grid '" + name + "'";
        compression_ = read<std::uint32_t>("the compression flags of " + where);
        metadata("the metadata of " + where);
        const std::string map = string("the transform of " + where);
        if (!openvdb::math::MapRegistry::isRegistered(map)) {
            fail(where + ": unknown transform '" + map + "'");
        }
        // The maps are of fixed size: OpenVDB reads them here as it will.
        openvdb::io::setVersion(in_, openvdb::VersionId(library_.first, library_.second), version_);
        openvdb::math::MapRegistry::createMap(map)->read(in_);
        if (!in_) {
            fail("truncated in the transform of " + where);
        }
        if (!floatTree) {
            return;
        }
        (void)read<std::int32_t>("the tree of " + where);  // buffer count
        // The background and the tiles' values are whole floats even in a half-float grid
        // (RootNode::readTopology reads sizeof(ValueType)); only node values are halves.
        in_.seekg(4, std::ios::cur);
        const auto tiles = read<std::uint32_t>("the root node of " + where);
        const auto children = read<std::uint32_t>("the root node of " + where);
        // A tile is its origin, value and active flag; a child at least its origin and the
        // two 4096-byte masks of a 32^3 internal node.
        const std::uint64_t need =
            std::uint64_t(tiles) * (12 + 4 + 1) + std::uint64_t(children) * (12 + 2 * 4096);
        const std::int64_t at = in_.tellg();
        if (at < 0 || at > blockPos || need > std::uint64_t(blockPos - at)) {
            fail(where + ": a root node of " + std::to_string(tiles) + " tiles and " +
                 std::to_string(children) + " children needs at least " + std::to_string(need) +
                 " bytes, more than the grid's");
        }
        in_.seekg(std::int64_t(tiles) * (12 + 4 + 1), std::ios::cur);
        tree(where, children, half, blockPos, endPos);
    }

    /// The nodes of a float tree (5-4-3) below the root's `children`: their masks and value
    /// blocks in the topology (up to blockPos), then each leaf's mask and values in the
    /// buffers (up to endPos), in the order OpenVDB reads them. Each block's stored size is
    /// checked against the values it must hold before OpenVDB reads it: OpenVDB 10 reads a
    /// raw block of the size the file gives into the node's buffer and compares the sizes
    /// only afterwards (a heap overflow, found by fuzz_vdb), and allocates a compressed
    /// block's size as given (up to 7e18 bytes in the fuzzer's files).
    void tree(const std::string& where,
              std::uint32_t children,
              bool half,
              std::int64_t blockPos,
              std::int64_t endPos) {
        std::vector<std::vector<std::uint64_t>> leafMasks;  // in read order
        std::array<std::int32_t, 3> previous{};
        for (std::uint32_t c = 0; c < children; ++c) {
            std::array<std::int32_t, 3> origin{};
            for (auto& v : origin) {
                v = read<std::int32_t>("the root node of " + where);
            }
            // OpenVDB writes the root's children in order; its buffers follow that order
            // whatever order the file lists them in, so a file out of order is not one it
            // wrote (and a repeated origin leaks the first node).
            if (c > 0 && !(previous < origin)) {
                fail(where + ": the root node's children are not in order of their origins");
            }
            previous = origin;
            const auto childMask = mask(where, 32 * 32 * 32);
            const auto valueMask = mask(where, 32 * 32 * 32);
            values(where, 32 * 32 * 32, valueMask, half, blockPos);
            for (std::size_t i = 0; i < 32 * 32 * 32; ++i) {
                if (!bit(childMask, i)) {
                    continue;
                }
                const auto childMask4 = mask(where, 16 * 16 * 16);
                const auto valueMask4 = mask(where, 16 * 16 * 16);
                values(where, 16 * 16 * 16, valueMask4, half, blockPos);
                for (std::size_t k = 0; k < 16 * 16 * 16; ++k) {
                    if (bit(childMask4, k)) {
                        leafMasks.push_back(mask(where, 8 * 8 * 8));
                    }
                }
            }
        }
        if (in_.tellg() > blockPos) {
            fail(where + ": its topology runs past the start of its buffers");
        }
        in_.seekg(blockPos);
        for (const auto& leafMask : leafMasks) {
            if (mask(where, 8 * 8 * 8) != leafMask) {
                fail(where + ": a leaf's value mask differs from the one in its topology");
            }
            values(where, 8 * 8 * 8, leafMask, half, endPos);
        }
    }

    std::vector<std::uint64_t> mask(const std::string& where, std::size_t bits) {
        std::vector<std::uint64_t> words(bits / 64);
        if (!in_.read(reinterpret_cast<char*>(words.data()), std::streamsize(bits / 8))) {
            fail("truncated in a node mask of " + where);
        }
        return words;
    }

    static bool bit(const std::vector<std::uint64_t>& m, std::size_t i) {
        return (m[i / 64] >> (i % 64)) & 1u;
    }

    /// One io::readCompressedValues block of a node of `count` values: its metadata byte,
    /// inactive values and selection mask, then the values, raw or in a sized blosc or zip
    /// chunk, which must end by `end`.
    void values(const std::string& where,
                std::size_t count,
                const std::vector<std::uint64_t>& valueMask,
                bool half,
                std::int64_t end) {
        using namespace openvdb::io;
        const auto meta = read<std::int8_t>("a node's values in " + where);
        if (meta < NO_MASK_OR_INACTIVE_VALS || meta > NO_MASK_AND_ALL_VALS) {
            fail(where + ": a node's values are stored in an unknown way (" +
                 std::to_string(int(meta)) + ")");
        }
        std::int64_t skip = 0;
        if (meta == NO_MASK_AND_ONE_INACTIVE_VAL || meta == MASK_AND_ONE_INACTIVE_VAL ||
            meta == MASK_AND_TWO_INACTIVE_VALS) {
            skip += meta == MASK_AND_TWO_INACTIVE_VALS ? 8 : 4;  // whole floats
        }
        if (meta == MASK_AND_NO_INACTIVE_VALS || meta == MASK_AND_ONE_INACTIVE_VAL ||
            meta == MASK_AND_TWO_INACTIVE_VALS) {
            skip += std::int64_t(count / 8);  // the selection mask
        }
        in_.seekg(skip, std::ios::cur);
        std::size_t stored = count;
        if ((compression_ & COMPRESS_ACTIVE_MASK) && meta != NO_MASK_AND_ALL_VALS) {
            stored = 0;
            for (const std::uint64_t w : valueMask) {
                stored += std::size_t(std::popcount(w));
            }
        }
        const std::int64_t bytes = std::int64_t(stored) * (half ? 2 : 4);
        if (stored == 0 && half) {
            return;  // HalfReader reads nothing for no values
        }
        std::int64_t length = bytes;
        if (compression_ & (COMPRESS_BLOSC | COMPRESS_ZIP)) {
            const auto size = read<std::int64_t>("a node's values in " + where);
            if (size <= 0 && -size != bytes) {
                fail(where + ": a node's raw block of " + std::to_string(-size) +
                     " bytes, where its " + std::to_string(stored) + " values take " +
                     std::to_string(bytes));
            }
            length = size <= 0 ? -size : size;
        }
        const std::int64_t at = in_.tellg();
        if (at < 0 || at > end || length > end - at) {
            fail(where + ": a node's block of " + std::to_string(length) + " bytes at byte " +
                 std::to_string(at) + " runs past byte " + std::to_string(end) +
                 ", the end of its part of the file");
        }
        in_.seekg(length, std::ios::cur);
    }

    fs::path file_;
    std::ifstream in_;
    std::uint64_t size_ = 0;
    std::uint32_t version_ = 0;
    std::uint32_t compression_ = 0;  ///< of the grid being walked
    std::pair<std::uint32_t, std::uint32_t> library_{0, 0};
};

}  // namespace

void initialize() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::FloatGrid::Ptr readFloatGrid(const fs::path& file,
                                      const std::string& name,
                                      const std::string& hint) {
    initialize();
    if (!fs::exists(file)) {
        throw Error(file.string() + ": no such file" + (hint.empty() ? "" : " (" + hint + ")"));
    }
    VdbScan(file).run(name);
    openvdb::GridBase::Ptr base;
    std::string names;
    try {
        openvdb::io::File f(file.string());
        f.open(false);
        for (auto it = f.beginName(); it != f.endName(); ++it) {
            names += (names.empty() ? "" : ", ") + it.gridName();
        }
        if (f.hasGrid(name)) {
            base = f.readGrid(name);
        }
        f.close();
    } catch (const std::bad_alloc&) {
        // A compressed block's size is read from the file and allocated as it stands
        // (io::bloscFromStream); fuzz_vdb found files claiming 10^18 bytes.
        throw Error(file.string() +
                    ": cannot read OpenVDB file: a block claims more memory than this machine "
                    "has (a corrupt size in the file)");
    } catch (const std::exception& e) {
        // openvdb::Exception, and what the streams and allocations below it throw.
        throw Error(file.string() + ": cannot read OpenVDB file: " + e.what());
    }
    if (!base) {
        throw Error(file.string() + ": no grid '" + name +
                    "'; found: " + (names.empty() ? "none" : names));
    }
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid) {
        throw Error(file.string() + ": grid '" + name + "': expected a float grid, found " +
                    base->valueType());
    }
    if (!grid->hasUniformVoxels() || !grid->transform().isLinear()) {
        throw Error(file.string() + ": grid '" + name + "': expected uniform cubic voxels");
    }
    if (grid->activeVoxelCount() == 0) {
        throw Error(file.string() + ": grid '" + name + "': has no active voxels");
    }
    return grid;
}

fs::path findGridFile(const fs::path& path, const std::string& name, const std::string& hint) {
    if (!fs::is_directory(path)) {
        return path;
    }
    const fs::path direct = path / (name + ".vdb");
    if (fs::exists(direct)) {
        return direct;
    }
    initialize();
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(path)) {
        if (e.is_regular_file() && e.path().extension() == ".vdb") {
            files.push_back(e.path());
        }
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
        try {
            VdbScan(f).run("");
            openvdb::io::File file(f.string());
            file.open(false);
            const bool has = file.hasGrid(name);
            file.close();
            if (has) {
                return f;
            }
        } catch (const std::exception&) {
            // Not a readable .vdb (an Error of the scan, or OpenVDB's): the next one may hold
            // the grid.
        }
    }
    throw Error(path.string() + ": no .vdb file holds a grid '" + name + "'" +
                (hint.empty() ? "" : " (" + hint + ")"));
}

void writeGrids(const fs::path& file,
                const openvdb::GridPtrVec& grids,
                const openvdb::MetaMap& fileMetadata) {
    initialize();
    AtomicFile atomic(file, AtomicFile::Folder::create);
    try {
        openvdb::io::File out(atomic.path().string());
        out.write(grids, fileMetadata);
        out.close();
    } catch (const std::exception& e) {
        throw Error(file.string() + ": cannot write OpenVDB file: " + e.what());
    }
    atomic.commit();
}

void writeGrid(const fs::path& file, const openvdb::GridBase::Ptr& grid, const std::string& name) {
    openvdb::GridBase::Ptr named = grid->copyGrid();  // shares the tree
    named->setName(name);
    writeGrids(file, {named});
}

geometry::BoundingBox activeWorldBounds(const openvdb::FloatGrid& grid) {
    const openvdb::CoordBBox b = grid.evalActiveVoxelBoundingBox();
    const auto lo = grid.indexToWorld(b.min().asVec3d() - openvdb::Vec3d(0.5));
    const auto hi = grid.indexToWorld(b.max().asVec3d() + openvdb::Vec3d(0.5));
    return {Vec3d(lo.x(), lo.y(), lo.z()), Vec3d(hi.x(), hi.y(), hi.z())};
}

}  // namespace spindrift::vdb
