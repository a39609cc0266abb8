// SPDX-License-Identifier: GPL-3.0-or-later
#include "volume/vdb_io.hpp"

#include "core/error.hpp"
#include "core/output_file.hpp"
#include "core/text.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <unistd.h>

namespace tomodem::volume {

namespace fs = std::filesystem;

namespace {

void init_vdb() {
    static const bool done = [] {
        openvdb::initialize();
        return true;
    }();
    (void)done;
}

// OpenVDB refuses a scale map whose determinant is below 3 * Tolerance<double> = 3e-15
// (math/Maps.h), i.e. cubic voxels under 14.4 um when the transform is in metres. Such grids
// get their transform in millimetres (1 um voxels: determinant 1e-9), say so in
// "voxel_size_unit", and keep the exact size in metres as metadata "voxel_size_m". A margin
// (1e-14 rather than 3e-15) keeps grids away from the edge of what OpenVDB accepts.
constexpr double min_metre_determinant = 1e-14;

bool transform_in_mm(const std::array<double, 3>& vs) {
    return vs[0] * vs[1] * vs[2] < min_metre_determinant;
}

openvdb::math::Transform::Ptr transform_for(const std::array<double, 3>& vs) {
    const double unit = transform_in_mm(vs) ? 1e3 : 1.0;
    const openvdb::Vec3d scale(vs[0] * unit, vs[1] * unit, vs[2] * unit);
    auto map = std::make_shared<openvdb::math::ScaleTranslateMap>(scale, 0.5 * scale);
    return std::make_shared<openvdb::math::Transform>(map);
}

openvdb::CoordBBox bbox_of(const Dims& d) {
    return {openvdb::Coord(0, 0, 0),
            openvdb::Coord(static_cast<int>(d.nx - 1), static_cast<int>(d.ny - 1),
                           static_cast<int>(d.nz - 1))};
}

void check_dims(const Dims& d) {
    const std::int64_t limit = std::numeric_limits<int>::max();
    if (d.nx < 1 || d.ny < 1 || d.nz < 1 || d.nx > limit || d.ny > limit || d.nz > limit)
        throw std::invalid_argument("volume dimensions out of range for a VDB grid");
}

template <class GridT>
void decorate(GridT& grid, const std::string& name, const Dims& dims,
              const std::array<double, 3>& vs, const std::string& provenance,
              const GridMetadata& meta) {
    grid.setName(name);
    grid.setTransform(transform_for(vs));
    grid.insertMeta("volume_dims", openvdb::Vec3IMetadata(openvdb::Vec3i(
                                       static_cast<int>(dims.nx), static_cast<int>(dims.ny),
                                       static_cast<int>(dims.nz))));
    if (transform_in_mm(vs)) {
        grid.insertMeta("voxel_size_unit", openvdb::StringMetadata("mm"));
        grid.insertMeta("voxel_size_m",
                        openvdb::Vec3DMetadata(openvdb::Vec3d(vs[0], vs[1], vs[2])));
    } else {
        grid.insertMeta("voxel_size_unit", openvdb::StringMetadata("m"));
    }
    if (!provenance.empty())
        grid.insertMeta("provenance", openvdb::StringMetadata(provenance));
    for (const auto& [k, v] : meta.numbers)
        grid.insertMeta(k, openvdb::DoubleMetadata(v));
    for (const auto& [k, v] : meta.strings)
        grid.insertMeta(k, openvdb::StringMetadata(v));
}

template <class GridT, class T>
typename GridT::Ptr dense_to_grid(const Volume<T>& v, typename GridT::ValueType background) {
    check_dims(v.dims);
    auto grid = GridT::create(background);
    openvdb::tools::Dense<const T, openvdb::tools::LayoutXYZ> dense(bbox_of(v.dims),
                                                                    v.values.data());
    openvdb::tools::copyFromDense(dense, *grid, background);
    return grid;
}

[[noreturn]] void bad(const fs::path& path, const std::string& what) {
    throw InputError("'" + path.string() + "': " + what);
}

// OpenVDB reads lengths and counts without checking them against the file, so a truncated file
// makes it allocate gigabytes or decode garbage. Walk the header and grid table first (the
// layout of openvdb::io::Archive::readHeader and GridDescriptor::read) and check that every
// length and every grid's extent lies inside the file.
void check_vdb_extents(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    const auto size = static_cast<std::uint64_t>(fs::file_size(path));
    std::uint64_t pos = 0;
    const auto truncated = [&] { bad(path, "not a readable VDB file (truncated)"); };
    const auto skip = [&](std::uint64_t n) {
        if (n > size - pos)
            truncated();
        pos += n;
        in.seekg(static_cast<std::streamoff>(pos));
    };
    const auto read = [&](auto& value) {
        if (sizeof value > size - pos || !in.read(reinterpret_cast<char*>(&value), sizeof value))
            truncated();
        pos += sizeof value;
    };
    const auto skip_string = [&] {
        std::uint32_t n = 0;
        read(n);
        skip(n);
    };
    std::int64_t magic = 0;
    std::uint32_t version = 0, library[2];
    char has_offsets = 0;
    read(magic);
    if (magic != openvdb::OPENVDB_MAGIC)
        bad(path, "not a readable VDB file (no VDB magic number)");
    read(version);
    // Older layouts differ; OpenVDB itself is left to judge them.
    if (version < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION)
        return;
    read(library);
    read(has_offsets);
    skip(36); // the UUID, as text
    std::int32_t entries = 0, grids = 0;
    read(entries);
    for (std::int32_t i = 0; i < entries; ++i) {
        skip_string(); // name
        skip_string(); // type
        skip_string(); // value, its size first
    }
    read(grids);
    if (grids < 0 || entries < 0)
        truncated();
    if (has_offsets == 0)
        return;
    for (std::int32_t i = 0; i < grids; ++i) {
        skip_string(); // unique name
        skip_string(); // grid type
        skip_string(); // instance parent
        std::int64_t grid_pos = 0, block_pos = 0, end_pos = 0;
        read(grid_pos);
        read(block_pos);
        read(end_pos);
        if (grid_pos < static_cast<std::int64_t>(pos) || block_pos < grid_pos ||
            end_pos < block_pos || static_cast<std::uint64_t>(end_pos) > size)
            truncated();
        pos = static_cast<std::uint64_t>(end_pos);
        in.seekg(end_pos);
    }
}

openvdb::GridBase::Ptr open_grid(const fs::path& path, const std::string& name) {
    init_vdb();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw InputError("'" + path.string() + "' does not exist");
    check_vdb_extents(path);
    try {
        openvdb::io::File file(path.string());
        file.open(false);
        if (!file.hasGrid(name)) {
            std::string names;
            for (auto it = file.beginName(); it != file.endName(); ++it)
                names += (names.empty() ? "" : ", ") + it.gridName();
            file.close();
            bad(path,
                "no grid named '" + name + "' (grids: " + (names.empty() ? "none" : names) + ")");
        }
        auto grid = file.readGrid(name);
        file.close();
        return grid;
    } catch (const openvdb::Exception& e) {
        bad(path, std::string("not a readable VDB file (") + e.what() + ")");
    }
}

// A few bytes of volume_dims, or one voxel far from the origin, can ask for a dense volume
// larger than any memory (or than a voxel count can hold): refuse it before allocating.
void check_dense_size(const fs::path& path, const std::string& name, const Dims& d,
                      std::size_t voxel_bytes) {
    const double voxels =
        static_cast<double>(d.nx) * static_cast<double>(d.ny) * static_cast<double>(d.nz);
    const double memory =
        static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
    const std::int64_t max_extent = std::numeric_limits<int>::max();
    if (d.nx > max_extent || d.ny > max_extent || d.nz > max_extent ||
        voxels * static_cast<double>(voxel_bytes) > memory)
        bad(path, fmt::format("grid '{}' spans {} x {} x {} voxels: {:.3g} GB as a dense volume, "
                              "more than this machine's {:.3g} GB of memory",
                              name, d.nx, d.ny, d.nz,
                              voxels * static_cast<double>(voxel_bytes) / 1e9, memory / 1e9));
}

template <class T, class GridT>
Volume<T> grid_to_dense(const fs::path& path, const std::string& name, const char* kind) {
    auto base = open_grid(path, name);
    auto grid = openvdb::gridPtrCast<GridT>(base);
    if (!grid)
        bad(path,
            fmt::format("grid '{}' is a {} grid, expected {}", name, base->valueType(), kind));
    Volume<T> v;
    if (auto exact = grid->template getMetadata<openvdb::Vec3DMetadata>("voxel_size_m")) {
        const auto vs = exact->value();
        v.voxel_size_m = {vs[0], vs[1], vs[2]};
    } else {
        const auto unit = grid->template getMetadata<openvdb::StringMetadata>("voxel_size_unit");
        const std::string u = unit ? unit->value() : "m";
        if (u != "m" && u != "mm")
            bad(path, "grid '" + name + "' has voxel_size_unit '" + u + "' (expected m or mm)");
        const double to_m = u == "mm" ? 1e-3 : 1.0;
        const auto vs = grid->transform().voxelSize();
        v.voxel_size_m = {vs[0] * to_m, vs[1] * to_m, vs[2] * to_m};
    }
    if (auto meta = grid->template getMetadata<openvdb::Vec3IMetadata>("volume_dims")) {
        const auto d = meta->value();
        v.dims = {d[0], d[1], d[2]};
    } else {
        const auto box = grid->evalActiveVoxelBoundingBox();
        if (box.empty() || box.min().x() < 0 || box.min().y() < 0 || box.min().z() < 0)
            bad(path, "grid '" + name + "' has no volume_dims and no active voxels at >= 0");
        // In 64 bits: a voxel at the largest coordinate would overflow an int.
        const std::int64_t one = 1;
        v.dims = {box.max().x() + one, box.max().y() + one, box.max().z() + one};
    }
    if (v.dims.nx < 1 || v.dims.ny < 1 || v.dims.nz < 1)
        bad(path, "grid '" + name + "' has invalid volume_dims");
    check_dense_size(path, name, v.dims, sizeof(T));
    v.values.assign(v.dims.count(), T{});
    openvdb::tools::Dense<T, openvdb::tools::LayoutXYZ> dense(bbox_of(v.dims), v.values.data());
    openvdb::tools::copyToDense(*grid, dense);
    return v;
}

} // namespace

struct VdbWriter::Impl {
    std::string provenance;
    openvdb::GridPtrVec grids;
};

VdbWriter::VdbWriter(std::string provenance_json) : impl_(std::make_unique<Impl>()) {
    init_vdb();
    impl_->provenance = std::move(provenance_json);
}

VdbWriter::~VdbWriter() = default;

void VdbWriter::add_gray(const std::string& name, const Volume<float>& gray,
                         const GridMetadata& meta) {
    auto grid = dense_to_grid<openvdb::FloatGrid>(gray, 0.0f);
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    decorate(*grid, name, gray.dims, gray.voxel_size_m, impl_->provenance, meta);
    impl_->grids.push_back(grid);
}

void VdbWriter::add_gray(const std::string& name, const Volume<std::uint16_t>& gray,
                         const GridMetadata& meta) {
    Volume<float> f;
    f.dims = gray.dims;
    f.voxel_size_m = gray.voxel_size_m;
    f.values.assign(gray.values.begin(), gray.values.end());
    add_gray(name, f, meta);
}

void VdbWriter::add_mask(const std::string& name, const Volume<std::uint8_t>& mask,
                         const GridMetadata& meta) {
    Volume<std::uint8_t> binary = mask;
    for (auto& x : binary.values)
        x = x ? 1 : 0;
    auto grid = dense_to_grid<openvdb::BoolGrid>(binary, false);
    decorate(*grid, name, mask.dims, mask.voxel_size_m, impl_->provenance, meta);
    impl_->grids.push_back(grid);
}

void VdbWriter::add_labels(const std::string& name, const Volume<std::uint8_t>& labels,
                           const GridMetadata& meta) {
    auto grid = dense_to_grid<openvdb::Int32Grid>(labels, 0);
    decorate(*grid, name, labels.dims, labels.voxel_size_m, impl_->provenance, meta);
    impl_->grids.push_back(grid);
}

void VdbWriter::add_ids(const std::string& name, const Volume<std::int32_t>& ids,
                        const GridMetadata& meta) {
    auto grid = dense_to_grid<openvdb::Int32Grid>(ids, 0);
    decorate(*grid, name, ids.dims, ids.voxel_size_m, impl_->provenance, meta);
    impl_->grids.push_back(grid);
}

namespace {

// openvdb::io::File::write never checks its stream after writing, so a full disk would pass
// for a finished file: write the same archive to a stream we check.
class CheckedArchive : public openvdb::io::Archive {
public:
    void write_to(const fs::path& path, const openvdb::GridPtrVec& grids) const {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        if (!out)
            throw std::runtime_error("cannot write '" + path.string() + "'");
        Archive::write(out, grids, /*seekable=*/true);
        finish_output(out, path);
    }
};

} // namespace

void VdbWriter::write(const fs::path& path) {
    try {
        CheckedArchive().write_to(path, impl_->grids);
    } catch (const openvdb::Exception& e) {
        throw std::runtime_error("cannot write '" + path.string() + "': " + e.what());
    }
}

std::vector<VdbGridInfo> list_vdb_grids(const fs::path& path) {
    init_vdb();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw InputError("'" + path.string() + "' does not exist");
    check_vdb_extents(path);
    std::vector<VdbGridInfo> out;
    try {
        openvdb::io::File file(path.string());
        file.open(false);
        auto grids = file.readAllGridMetadata();
        file.close();
        for (const auto& g : *grids) {
            VdbGridInfo info;
            info.name = g->getName();
            const std::string t = g->valueType();
            info.type = t == "bool" ? "bool" : t;
            for (auto it = g->beginMeta(); it != g->endMeta(); ++it) {
                const std::string type = it->second->typeName();
                if (type == "double" || type == "float" || type == "int32" || type == "int64")
                    info.metadata.numbers[it->first] = std::stod(it->second->str());
                else
                    info.metadata.strings[it->first] = it->second->str();
            }
            out.push_back(std::move(info));
        }
    } catch (const openvdb::Exception& e) {
        throw InputError("'" + path.string() + "': not a readable VDB file (" + e.what() + ")");
    }
    return out;
}

Volume<float> read_vdb_gray(const fs::path& path, const std::string& name) {
    return grid_to_dense<float, openvdb::FloatGrid>(path, name, "float");
}

Volume<std::uint8_t> read_vdb_mask(const fs::path& path, const std::string& name) {
    return grid_to_dense<std::uint8_t, openvdb::BoolGrid>(path, name, "bool");
}

Volume<std::uint8_t> read_vdb_labels(const fs::path& path, const std::string& name) {
    const auto labels = grid_to_dense<std::int32_t, openvdb::Int32Grid>(path, name, "int32");
    Volume<std::uint8_t> v;
    v.dims = labels.dims;
    v.voxel_size_m = labels.voxel_size_m;
    v.values.resize(labels.values.size());
    for (std::size_t i = 0; i < labels.values.size(); ++i) {
        const auto x = labels.values[i];
        if (x < 0 || x > 255)
            bad(path, fmt::format("grid '{}' holds label {} outside 0..255", name, x));
        v.values[i] = static_cast<std::uint8_t>(x);
    }
    return v;
}

Volume<std::int32_t> read_vdb_ids(const fs::path& path, const std::string& name) {
    auto ids = grid_to_dense<std::int32_t, openvdb::Int32Grid>(path, name, "int32");
    for (const auto x : ids.values)
        if (x < 0)
            bad(path, fmt::format("grid '{}' holds object id {}, ids are >= 0", name, x));
    return ids;
}

bool has_vdb_grid(const std::filesystem::path& path, const std::string& name) {
    if (to_lower(path.extension().string()) != ".vdb")
        return false;
    const auto grids = list_vdb_grids(path);
    return std::any_of(grids.begin(), grids.end(),
                       [&](const VdbGridInfo& g) { return g.name == name; });
}

} // namespace tomodem::volume
