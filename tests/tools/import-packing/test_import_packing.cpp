// SPDX-License-Identifier: GPL-3.0-or-later
// import-packing as a user runs it, and the codes the packings go to: each text format round
// trips a tagged packing exactly, and LIGGGHTS, LAMMPS and YADE (when installed) read what we
// write and give back what they read.
#include "packing/packing.hpp"
#include "same_packing.hpp"
#include "test_support.hpp"

#include <cstdlib>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace tomodem;
using namespace tomodem::packing;
namespace fs = std::filesystem;

namespace {

/// A tagged specimen as tag-phases writes it: ids with gaps, both phases, three aggregates.
Packing tagged() {
    Packing p;
    p.box = {{0, 0, 0}, {1e-2, 1e-2, 1e-2}};
    for (int i = 0; i < 6; ++i)
        p.add({(1 + i) / 7.0 * 1e-2, (1 + (i * 3) % 6) / 7.0 * 1e-2, 5e-3 + 1e-4 * i / 3.0},
              (2.0 + i) / 3.0 * 1e-4);
    p.id = {0, 2, 3, 7, 8, 12};
    p.phase = {1, 2, 2, 1, 2, 2};
    p.aggregate_id = {-1, 0, 0, -1, 1, 4};
    return p;
}

fs::path tagged_file(const fs::path& dir) {
    write_packing(dir / "tagged.h5", tagged(), "{}");
    return dir / "tagged.h5";
}

/// The program's path if it is on PATH, else "".
void export_to(const fs::path& h5, const fs::path& text) {
    const auto r = test::run_tool("import-packing", {h5.string(), text.string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
}

Packing import_from(const fs::path& text, const fs::path& h5) {
    const auto r = test::run_tool("import-packing", {text.string(), h5.string(), "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_packing(h5);
}

/// Runs a LAMMPS-family input script in `dir`; its stdout and stderr on failure.
void run_md(const std::string& program, const fs::path& dir, const std::string& script) {
    std::ofstream(dir / "in.tomodem") << script;
    const auto r = test::run_shell("cd " + test::shell_quote(dir.string()) + " && " + program +
                                   " -in in.tomodem -log none");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    ASSERT_EQ(r.out.find("ERROR"), std::string::npos) << r.out;
}

} // namespace

TEST(ImportPacking, EveryTextFormatRoundTripsATaggedPacking) {
    const auto dir = test::scratch_dir();
    const auto h5 = tagged_file(dir);
    for (const char* name : {"p.csv", "p.txt", "p.data", "p.dump"}) {
        const auto r =
            test::run_tool("import-packing", {h5.string(), (dir / name).string(), "--report",
                                              (dir / "r.json").string(), "-q"});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        std::ifstream report(dir / "r.json");
        EXPECT_EQ(nlohmann::json::parse(report)["direction"], "hdf5-to-text");
        test::expect_same_packing(import_from(dir / name, dir / "back.h5"), tagged(), name);
    }
    // An explicit --format wins over the extension, both ways.
    auto r = test::run_tool(
        "import-packing", {h5.string(), (dir / "p.out").string(), "--format", "lammps-data", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_tool("import-packing", {(dir / "p.out").string(), (dir / "b.h5").string(),
                                          "--format", "lammps-data", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    test::expect_same_packing(read_packing(dir / "b.h5"), tagged(), "--format lammps-data");
    r = test::run_tool("import-packing", {h5.string(), (dir / "p.xyz").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("give --format"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "p.xyz"));
}

TEST(ImportPacking, ACommaDecimalFileIsRefusedAndWritesNothing) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "eu.csv") << "x;y;z;r\n0,001;0,002;0,003;0,0005\n";
    const auto r =
        test::run_tool("import-packing", {(dir / "eu.csv").string(), (dir / "p.h5").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("line 2: '0,001' is not a number: a decimal comma?"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "p.h5"));
}

TEST(ImportPackingPeers, LiggghtsAndLammpsReadTheDataFileAndGiveItBack) {
    const std::pair<const char*, const char*> peers[] = {
        // The dump line format, full precision, in each code's write_dump syntax.
        {"liggghts", "modify format \"%d %d %.17g %.17g %.17g %.17g\""},
        {"lmp", "modify format line \"%d %d %.17g %.17g %.17g %.17g\""}};
    int ran = 0;
    for (const auto& [name, format] : peers) {
        const std::string program = test::find_program(name);
        if (program.empty()) {
            std::cout << "[ SKIPPED  ] " << name << " is not installed (Debian: "
                      << (std::string(name) == "lmp" ? "lammps" : "liggghts") << ")\n";
            continue;
        }
        ++ran;
        const auto dir = test::scratch_dir() / name;
        fs::create_directories(dir);
        export_to(tagged_file(dir), dir / "specimen.data");
        run_md(program, dir,
               "units si\natom_style sphere\nboundary f f f\nread_data specimen.data\n"
               "write_dump all custom peer.dump id type x y z radius " +
                   std::string(format) + "\n");
        // The peer's dump has no molecule column: everything but the aggregates comes back.
        auto expected = tagged();
        expected.aggregate_id.clear();
        test::expect_same_packing(import_from(dir / "peer.dump", dir / "back.h5"), expected, name);
    }
    if (ran == 0)
        GTEST_SKIP() << "neither liggghts nor lmp is installed (Debian: liggghts, lammps)";
}

TEST(ImportPackingPeers, LiggghtsReadsTheDump) {
    const std::string program = test::find_program("liggghts");
    if (program.empty())
        GTEST_SKIP() << "liggghts is not installed (Debian: liggghts)";
    const auto dir = test::scratch_dir();
    export_to(tagged_file(dir), dir / "specimen.dump");
    run_md(program, dir,
           "units si\natom_style sphere\nboundary f f f\n"
           "region box block 0 0.01 0 0.01 0 0.01\ncreate_box 3 box\n"
           "read_dump specimen.dump 0 x y z radius box yes add yes\n"
           "write_dump all custom peer.dump id x y z radius modify format "
           "\"%d %.17g %.17g %.17g %.17g\"\n");
    // LIGGGHTS' read_dump takes positions and radii (ids renumbered, types not read).
    std::ifstream in(dir / "peer.dump");
    std::string line;
    for (int k = 0; k < 9; ++k)
        std::getline(in, line);
    const auto p = tagged();
    std::size_t n = 0;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::int64_t id = 0;
        double x, y, z, r;
        s >> id >> x >> y >> z >> r;
        ASSERT_LT(n, p.size());
        EXPECT_EQ((std::array<double, 3>{x, y, z}), p.position[n]) << line;
        EXPECT_EQ(r, p.radius[n]) << line;
        ++n;
    }
    EXPECT_EQ(n, p.size());
}

TEST(ImportPackingPeers, YadeLoadsTheExportWithItsAttributes) {
    const std::string program = test::find_program("yade");
    if (program.empty())
        GTEST_SKIP() << "yade is not installed (Debian: yade, about 900 MB with its Qt, MPI and "
                        "SciPy dependencies, so not in scripts/install-deps.sh)";
    const auto dir = test::scratch_dir();
    export_to(tagged_file(dir), dir / "specimen.txt");
    std::ofstream(dir / "load.py")
        << "from yade import ymport\n"
           "plain = ymport.text('specimen.txt')\n"
           "attrs = []\n"
           "spheres = ymport.textExt('specimen.txt', format='x_y_z_r_attrs', attrs=attrs)\n"
           "O.bodies.append(spheres)\n"
           "for b, a in zip(O.bodies, attrs):\n"
           "    p = b.state.pos\n"
           "    print('sphere %r %r %r %r %s' % (p[0], p[1], p[2], b.shape.radius, ' '.join(a)))\n"
           "print('plain %d' % len(plain))\n";
    const auto r = test::run_shell("cd " + test::shell_quote(dir.string()) + " && " + program +
                                   " -n -x load.py");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const auto p = tagged();
    std::istringstream out(r.out);
    std::string line;
    std::size_t n = 0;
    bool plain = false;
    while (std::getline(out, line)) {
        std::istringstream s(line);
        std::string word;
        s >> word;
        if (word == "plain") {
            std::size_t count = 0;
            s >> count;
            EXPECT_EQ(count, p.size());
            plain = true;
        }
        if (word != "sphere")
            continue;
        double x, y, z, radius;
        std::int64_t id;
        int phase, aggregate;
        s >> x >> y >> z >> radius >> id >> phase >> aggregate;
        ASSERT_LT(n, p.size());
        EXPECT_EQ((std::array<double, 3>{x, y, z}), p.position[n]) << line;
        EXPECT_EQ(radius, p.radius[n]) << line;
        EXPECT_EQ(id, p.id[n]);
        EXPECT_EQ(phase, p.phase[n]);
        EXPECT_EQ(aggregate, p.aggregate_id[n]);
        ++n;
    }
    EXPECT_EQ(n, p.size()) << r.out << r.err;
    EXPECT_TRUE(plain) << r.out;
}
