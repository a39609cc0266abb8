// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Small meshes built by hand for the mesh and packer tests.
#include "mesh/tet_mesh.hpp"

namespace tomodem::test {

/// The unit cube [0, s]^3 cut into the 6 tetrahedra around its main diagonal (Kuhn).
inline mesh::TetMesh kuhn_cube(double s = 1.0) {
    mesh::TetMesh m;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i)
                m.nodes.push_back({i * s, j * s, k * s});
    // Node index i + 2 j + 4 k; every tetrahedron contains the diagonal 0-7.
    m.tetrahedra = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                    {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
    m.box = {{0, 0, 0}, {s, s, s}};
    mesh::reorient(m);
    return m;
}

} // namespace tomodem::test
