// SPDX-License-Identifier: GPL-3.0-or-later
// The VDB readers on well-formed files of fuzzed content, written with OpenVDB: grids of the
// types and names the tools use (and others), fuzzed transforms, metadata (volume_dims,
// voxel_size_m, voxel_size_unit, ...) and active voxels near the origin or far away. Then the
// grid list and every listed grid through each reader, which must refuse the other types.
// Corrupting a VDB file's bytes instead fuzzes OpenVDB's own parser, whose faults are not the
// readers' (OpenVDB 10 allocates strings and tree nodes by counts read from the file before
// checking them, and leaks the nodes of a tree whose reading fails).
#include "fuzz_support.hpp"
#include "volume/vdb_io.hpp"

#include <limits>
#include <openvdb/openvdb.h>

namespace {

// Coordinates all near the origin, or all three at one extreme (which no dense volume holds).
openvdb::Coord fuzzed_coord(FuzzedDataProvider& in) {
    constexpr std::int32_t far[] = {std::numeric_limits<std::int32_t>::max(),
                                    std::numeric_limits<std::int32_t>::min(), 1 << 20};
    if (in.ConsumeIntegralInRange(0, 7) == 0) {
        const std::int32_t x = in.PickValueInArray(far);
        return {x, x, x};
    }
    return {in.ConsumeIntegralInRange(-2, 9), in.ConsumeIntegralInRange(-2, 9),
            in.ConsumeIntegralInRange(-2, 9)};
}

void add_metadata(FuzzedDataProvider& in, openvdb::GridBase& grid) {
    constexpr const char* keys[] = {"volume_dims", "voxel_size_m", "voxel_size_unit", "provenance",
                                    "threshold"};
    const std::string key = in.PickValueInArray(keys);
    switch (in.ConsumeIntegralInRange(0, 4)) {
    case 0:
        grid.insertMeta(key, openvdb::Vec3IMetadata(fuzzed_coord(in).asVec3i()));
        break;
    case 1: {
        const double x = tomodem::fuzz::fuzzed_double(in), y = tomodem::fuzz::fuzzed_double(in);
        grid.insertMeta(key, openvdb::Vec3DMetadata({x, y, tomodem::fuzz::fuzzed_double(in)}));
        break;
    }
    case 2:
        grid.insertMeta(key, openvdb::StringMetadata(in.ConsumeBool()
                                                         ? in.PickValueInArray({"m", "mm", "{}"})
                                                         : in.ConsumeRandomLengthString(16)));
        break;
    case 3:
        grid.insertMeta(key, openvdb::DoubleMetadata(tomodem::fuzz::fuzzed_double(in)));
        break;
    default:
        grid.insertMeta(key, openvdb::Int32Metadata(in.ConsumeIntegral<std::int32_t>()));
        break;
    }
}

template <class GridT> openvdb::GridBase::Ptr fuzzed_grid(FuzzedDataProvider& in) {
    auto grid = GridT::create();
    auto accessor = grid->getAccessor();
    for (int n = in.ConsumeIntegralInRange(0, 6); n > 0; --n) {
        const auto xyz = fuzzed_coord(in);
        if constexpr (std::is_same_v<typename GridT::ValueType, bool>)
            accessor.setValueOn(xyz, in.ConsumeBool());
        else if constexpr (std::is_integral_v<typename GridT::ValueType>)
            accessor.setValueOn(xyz, in.ConsumeIntegralInRange(-2, 300));
        else
            accessor.setValueOn(
                xyz, static_cast<typename GridT::ValueType>(tomodem::fuzz::fuzzed_double(in)));
    }
    return grid;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tomodem::volume;
    static const bool initialised = (openvdb::initialize(), true);
    (void)initialised;
    FuzzedDataProvider in(data, size);
    openvdb::GridPtrVec grids;
    for (int g = in.ConsumeIntegralInRange(1, 3); g > 0; --g) {
        openvdb::GridBase::Ptr grid;
        switch (in.ConsumeIntegralInRange(0, 3)) {
        case 0:
            grid = fuzzed_grid<openvdb::FloatGrid>(in);
            break;
        case 1:
            grid = fuzzed_grid<openvdb::BoolGrid>(in);
            break;
        case 2:
            grid = fuzzed_grid<openvdb::Int32Grid>(in);
            break;
        default:
            grid = fuzzed_grid<openvdb::DoubleGrid>(in);
            break;
        }
        grid->setName(in.PickValueInArray({"gray", "pores", "phases", "x"}));
        try {
            grid->setTransform(
                openvdb::math::Transform::createLinearTransform(tomodem::fuzz::fuzzed_double(in)));
        } catch (const openvdb::Exception&) {
            // OpenVDB refuses a zero or non-finite voxel size itself; keep the unit transform.
        }
        for (int m = in.ConsumeIntegralInRange(0, 4); m > 0; --m)
            add_metadata(in, *grid);
        grids.push_back(grid);
    }
    const auto file = tomodem::fuzz::input_path("volume.vdb");
    openvdb::io::File(file.string()).write(grids);

    tomodem::fuzz::expect_only_input_errors([&] {
        for (const auto& grid : list_vdb_grids(file)) {
            tomodem::fuzz::expect_only_input_errors([&] { read_vdb_gray(file, grid.name); });
            tomodem::fuzz::expect_only_input_errors([&] { read_vdb_mask(file, grid.name); });
            tomodem::fuzz::expect_only_input_errors([&] { read_vdb_labels(file, grid.name); });
        }
    });
    return 0;
}
