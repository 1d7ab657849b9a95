// Writes the seed .vdb files of tests/data/vdb/valid (kept in git; rerun only to change them):
//   g++ -std=c++20 tests/fuzz/makeVdbSeeds.cpp -lopenvdb -ltbb -lImath-3_1 && ./a.out
//   tests/data/vdb/valid
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
int main(int, char** argv) {
    openvdb::initialize();
    const std::string dir = argv[1];
    {  // a level set as sphSurface writes it (default compression)
        auto s = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
            0.5f, openvdb::Vec3f(0.875f), 0.25f, 1.5f);
        s->setName("surface");
        openvdb::io::File f(dir + "/sphere.vdb");
        f.write({s});
        f.close();
    }
    {  // one active voxel, masks uncompressed: nearly every byte is structure the reader parses
        auto g = openvdb::FloatGrid::create(0.0f);
        g->setTransform(openvdb::math::Transform::createLinearTransform(0.1));
        g->tree().setValue(openvdb::Coord(1, 2, 3), 1.0f);
        g->setName("surface");
        openvdb::io::File f(dir + "/oneVoxel.vdb");
        f.setCompression(openvdb::io::COMPRESS_ACTIVE_MASK);
        f.write({g});
        f.close();
    }
    {  // two grids, the surface second, and file metadata
        auto d = openvdb::FloatGrid::create(0.0f);
        d->tree().setValue(openvdb::Coord(0, 0, 0), 0.5f);
        d->setName("density");
        auto s = openvdb::FloatGrid::create(0.1f);
        s->setGridClass(openvdb::GRID_LEVEL_SET);
        s->tree().setValue(openvdb::Coord(0, 0, 0), -0.05f);
        s->setName("surface");
        openvdb::MetaMap meta;
        meta.insertMeta("creator", openvdb::StringMetadata("sphSurface"));
        openvdb::io::File f(dir + "/twoGrids.vdb");
        f.setCompression(openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK);
        f.write({d, s}, meta);
        f.close();
    }
}
