// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/mesh_file.hpp"

#include "core/error.hpp"
#include "h5/file.hpp"
#include "vtk/vtk_xml.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace tomodem::mesh {

void write_mesh(const std::filesystem::path& path, const TetMesh& mesh,
                const std::string& provenance_json) {
    auto f = h5::File::create(path);
    f.set_attribute("/", "format", std::string(mesh_format));
    f.set_attribute("/", "format_version", mesh_format_version);
    f.set_attribute("/", "length_unit", std::string("m"));
    f.set_attribute("/", "provenance", provenance_json);
    f.set_attribute("/", "node_count", static_cast<std::int64_t>(mesh.nodes.size()));
    f.set_attribute("/", "tetrahedron_count", static_cast<std::int64_t>(mesh.tetrahedra.size()));
    std::vector<double> xyz;
    xyz.reserve(3 * mesh.nodes.size());
    for (const auto& p : mesh.nodes)
        xyz.insert(xyz.end(), p.begin(), p.end());
    f.write("/nodes/position", xyz, {mesh.nodes.size(), 3}, "m", true);
    std::vector<std::int64_t> tets;
    tets.reserve(4 * mesh.tetrahedra.size());
    for (const auto& t : mesh.tetrahedra)
        tets.insert(tets.end(), t.begin(), t.end());
    f.write("/tetrahedra/nodes", tets, {mesh.tetrahedra.size(), 4}, "", true);
    f.set_attribute("/tetrahedra/nodes", "meaning",
                    std::string("0-based rows of /nodes/position, positively oriented"));
    f.write("/box/min", std::vector<double>(mesh.box.min.begin(), mesh.box.min.end()), "m");
    f.write("/box/max", std::vector<double>(mesh.box.max.begin(), mesh.box.max.end()), "m");
    f.close();
}

TetMesh read_mesh(const std::filesystem::path& path) {
    const auto f = h5::File::open_read(path);
    auto bad = [&](const std::string& what) { throw InputError("'" + f.path() + "': " + what); };
    if (!f.has_attribute("/", "format") || f.string_attribute("/", "format") != mesh_format)
        bad("not a tomodem tetrahedral mesh (root attribute format != '" +
            std::string(mesh_format) + "')");
    for (const char* name : {"/nodes/position", "/box/min", "/box/max"})
        if (f.has_attribute(name, "unit") && f.string_attribute(name, "unit") != "m")
            bad(fmt::format("{} is in '{}', expected metres ('m')", name,
                            f.string_attribute(name, "unit")));
    TetMesh m;
    std::vector<std::size_t> dims;
    const auto xyz = f.read<double>("/nodes/position", &dims);
    if (dims.size() != 2 || dims[1] != 3)
        bad("/nodes/position must have shape [N][3]");
    m.nodes.resize(dims[0]);
    for (std::size_t i = 0; i < dims[0]; ++i)
        m.nodes[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
    const auto tets = f.read<std::int64_t>("/tetrahedra/nodes", &dims);
    if (dims.size() != 2 || dims[1] != 4)
        bad("/tetrahedra/nodes must have shape [M][4]");
    m.tetrahedra.resize(dims[0]);
    for (std::size_t i = 0; i < dims[0]; ++i)
        m.tetrahedra[i] = {tets[4 * i], tets[4 * i + 1], tets[4 * i + 2], tets[4 * i + 3]};
    const auto lo = f.read<double>("/box/min");
    const auto hi = f.read<double>("/box/max");
    if (lo.size() != 3 || hi.size() != 3)
        bad("/box/min and /box/max must hold 3 values");
    m.box = {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
    validate(m, f.path());
    reorient(m);
    return m;
}

void write_mesh_vtu(const std::filesystem::path& path, const TetMesh& mesh,
                    const std::string& provenance_json) {
    vtk::UnstructuredGrid g;
    g.points.reserve(3 * mesh.nodes.size());
    for (const auto& p : mesh.nodes)
        g.points.insert(g.points.end(), p.begin(), p.end());
    std::vector<double> min_angle, volume;
    for (const auto& t : mesh.tetrahedra) {
        g.connectivity.insert(g.connectivity.end(), t.begin(), t.end());
        g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
        g.types.push_back(vtk::tetra);
        const auto& a = mesh.nodes[t[0]];
        const auto& b = mesh.nodes[t[1]];
        const auto& c = mesh.nodes[t[2]];
        const auto& d = mesh.nodes[t[3]];
        const auto angles = dihedral_angles(a, b, c, d);
        min_angle.push_back(*std::min_element(angles.begin(), angles.end()) * 57.29577951308232);
        volume.push_back(tetrahedron_volume(a, b, c, d));
    }
    g.cell_data.push_back({"min_dihedral_deg", 1, std::move(min_angle)});
    g.cell_data.push_back({"volume_m3", 1, std::move(volume)});
    vtk::write_vtu(path, g, provenance_json);
}

} // namespace tomodem::mesh
