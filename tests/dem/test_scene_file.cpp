// SPDX-License-Identifier: GPL-3.0-or-later
// The scene file reader against its vocabulary (io/scene_keys.hpp, model/material_keys.hpp):
// every example scene and every scene the pipelines write parses; every key of the vocabulary is
// read (a value out of its range is refused, naming the key and its line); unknown keys and
// over-deep nesting are refused; docs/scene.md shows the vocabulary's tables.
#include "core/error.hpp"
#include "dem/io/scene_file.hpp"
#include "dem/io/scene_keys.hpp"
#include "dem/model/material_keys.hpp"
#include "test_support.hpp"

#include <array>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace tomodem;
using namespace tomodem::dem;
namespace fs = std::filesystem;

namespace {

const std::string materials = R"(
[materials.mortar]
density = 2250
micro_young_modulus = 18e9
shear_normal_stiffness_ratio = 0.2
tensile_strength = 3.5e6
softening = 2
cohesion = 10e6
link_friction_angle = 30
contact_friction_angle = 20
)";

/// A complete scene of the given loading type, with `extra` lines appended to table `table`.
std::string scene_text(const std::string& type, const std::string& table = "",
                       const std::string& extra = "") {
    std::map<std::string, std::string> tables = {
        {"packing", "file = \"p.h5\"\n"},
        {"model", ""},
        {"interface", ""},
        {"loading", fmt::format("type = \"{}\"\naxial_strain_rate = 1\nconfining_pressure = 1e6\n"
                                "pressure_rate = 1e9\n",
                                type)},
        {"stop", "axial_strain = 0.01\n"},
        {"numerics", ""},
        {"output", ""}};
    if (type == "hydrostatic") {
        tables["loading"] =
            "type = \"hydrostatic\"\nconfining_pressure = 1e6\npressure_rate = 1e9\n";
        tables["stop"] = "";
    }
    if (type.rfind("uniaxial", 0) == 0)
        tables["loading"] = fmt::format("type = \"{}\"\naxial_strain_rate = 1\n", type);
    if (type == "path") {
        tables["loading"] = "type = \"path\"\n";
        tables["stop"] = "";
        // One stage, of the kind that reads the key `extra` sets.
        std::string stage = "kind = \"triaxial_compression\"\naxial_strain_rate = 1\n"
                            "stop_axial_strain = 0.01\n";
        if (extra.rfind("mean_stress", 0) == 0 || extra.rfind("stress_rate", 0) == 0)
            stage = "kind = \"hydrostatic\"\nmean_stress = 1e6\nstress_rate = 1e9\n";
        if (extra.rfind("stress_ratio", 0) == 0)
            stage.replace(0, stage.find('\n'), "kind = \"proportional\"\nstress_ratio = 0.5");
        tables["loading.stage"] = stage;
    }
    std::string text = materials;
    if (table.rfind("materials.", 0) == 0) {
        const std::string header = "[" + table + "]\n";
        if (text.find(header) == std::string::npos)
            text += header + "density = 2650\n" + text.substr(text.find("micro_young_modulus"));
        text.insert(text.find(header) + header.size(), extra + "\n");
    }
    for (auto& [name, body] : tables) {
        if (name == table) {
            // A key set by `extra` replaces the base scene's line for it.
            const auto eq = extra.find(" = ");
            const auto at =
                eq == std::string::npos ? std::string::npos : body.find(extra.substr(0, eq + 3));
            if (at != std::string::npos)
                body.erase(at, body.find('\n', at) - at + 1);
            body += extra + "\n";
        }
        text += (name == "loading.stage" ? "[[" + name + "]]\n" : "[" + name + "]\n") + body;
    }
    return text;
}

io::SceneFile parse(const std::string& text) {
    return io::parse_scene(text, "scene.toml", ".");
}

std::string error_of(const std::string& text) {
    try {
        parse(text);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

/// The loading type under which a key is read.
std::string type_for(const io::SceneKey& k) {
    if (k.name == "platens" || k.name == "clamped_layer_thickness")
        return "uniaxial_compression";
    if (k.table == "loading.stage")
        return "path";
    return "triaxial";
}

/// How messages name a table: a path's stages by their number.
std::string shown_table(std::string_view table) {
    return table == "loading.stage" ? "loading.stage[1]" : std::string(table);
}

/// The line of the first occurrence of `what` in `text`, 1-based.
int line_of(const std::string& text, const std::string& what) {
    const auto at = text.find(what);
    return 1 +
           static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

} // namespace

TEST(SceneFile, EveryExampleSceneParses) {
    int parsed = 0;
    for (const auto& e : fs::directory_iterator(test::source_dir() / "examples" / "scenes")) {
        if (e.path().extension() != ".toml")
            continue;
        SCOPED_TRACE(e.path().string());
        const auto sf = io::read_scene(e.path());
        // Each example is named after its loading.
        const std::string name = e.path().stem().string();
        EXPECT_EQ(name.rfind(loading::loading_name(sf.scene.loading.type), 0), 0u) << name;
        EXPECT_GT(sf.scene.parameters.pair[model::mortar_mortar].micro_young_modulus, 0);
        EXPECT_FALSE(sf.packing_path.empty());
        ++parsed;
    }
    EXPECT_GE(parsed, 5);
}

TEST(SceneFile, EverySceneThePipelinesWriteParses) {
    const auto dir = test::scratch_dir();
    const std::string tests = "uc ut hydro tx50 tx650";
    int parsed = 0;
    for (const std::string pipeline : {"concrete", "mortar", "rock", "demo"}) {
        const fs::path out = dir / pipeline;
        std::string targets;
        for (const auto* t : {"uc", "ut", "hydro", "tx50", "tx650"})
            targets += " " + (out / "06-tests" / t / "scene.toml").string();
        const std::string command =
            fmt::format("make --no-print-directory -f {} OUT={} BIN=/nonexistent 'TESTS={}' "
                        "'CONFINEMENTS=50 650' {} 2>&1",
                        (test::source_dir() / "pipelines" / (pipeline + ".mk")).string(),
                        out.string(), tests, targets);
        FILE* p = ::popen(command.c_str(), "r");
        std::array<char, 4096> buf{};
        std::string log;
        while (std::fgets(buf.data(), buf.size(), p))
            log += buf.data();
        ASSERT_EQ(::pclose(p), 0) << command << "\n" << log;
        for (const auto* t : {"uc", "ut", "hydro", "tx50", "tx650"}) {
            const auto path = out / "06-tests" / t / "scene.toml";
            SCOPED_TRACE(path.string());
            io::SceneFile sf;
            ASSERT_NO_THROW(sf = io::read_scene(path));
            if (std::string(t) == "tx650") {
                EXPECT_EQ(sf.scene.loading.type, loading::LoadingType::triaxial);
                EXPECT_EQ(sf.scene.loading.confining_pressure, 650e6);
            }
            ++parsed;
        }
    }
    EXPECT_EQ(parsed, 20);
}

TEST(SceneFile, TheMinimalScenesParse) {
    for (const auto* type :
         {"uniaxial_compression", "uniaxial_tension", "hydrostatic", "triaxial", "path"})
        EXPECT_NO_THROW(parse(scene_text(type))) << type;
}

TEST(SceneFile, APathReadsItsStagesInOrder) {
    std::string text = scene_text("path");
    text += R"(
[[loading.stage]]
kind = "hydrostatic"
mean_stress = 100e6
stress_rate = 1e9
[[loading.stage]]
kind = "triaxial_extension"
axial_strain_rate = 0.5
unload = true
stop_deviator = -20e6
[[loading.stage]]
kind = "proportional"
axial_strain_rate = 0.5
stress_ratio = 0.3
stop_axial_stress = 200e6
stop_post_peak_stress_fraction = 0.8
[[loading.stage]]
kind = "oedometric"
axial_strain_rate = 0.5
stop_axial_strain = 0.05
)";
    const auto& stages = parse(text).scene.loading.stages;
    using loading::StageKind;
    ASSERT_EQ(stages.size(), 5u);
    EXPECT_EQ(stages[0].kind, StageKind::triaxial_compression);
    EXPECT_EQ(stages[1].kind, StageKind::hydrostatic);
    EXPECT_EQ(stages[1].mean_stress, 100e6);
    EXPECT_EQ(stages[2].kind, StageKind::triaxial_extension);
    EXPECT_TRUE(stages[2].unload);
    EXPECT_EQ(stages[2].axial_direction(), 1); // an extension unloaded shortens the axis
    EXPECT_EQ(*stages[2].stop_deviator, -20e6);
    EXPECT_EQ(stages[3].stress_ratio, 0.3);
    EXPECT_EQ(*stages[3].stop_axial_stress, 200e6);
    EXPECT_EQ(*stages[3].stop_post_peak_fraction, 0.8);
    EXPECT_FALSE(stages[3].stop_axial_strain);
    EXPECT_EQ(stages[4].kind, StageKind::oedometric);
}

TEST(SceneFile, TheLimitStateStopIsReadForATestAndForAStage) {
    EXPECT_FALSE(parse(scene_text("triaxial")).scene.loading.stop_at_limit_state);
    EXPECT_TRUE(parse(scene_text("triaxial", "stop", "limit_state = true"))
                    .scene.loading.stop_at_limit_state);
    std::string text = scene_text("path");
    text += "[[loading.stage]]\nkind = \"triaxial_compression\"\naxial_strain_rate = 1\n"
            "stop_at_limit_state = true\n";
    const auto& stages = parse(text).scene.loading.stages;
    ASSERT_EQ(stages.size(), 2u);
    EXPECT_FALSE(stages[0].stop_at_limit_state);
    EXPECT_TRUE(stages[1].stop_at_limit_state); // a stop of its own: no strain needed
    EXPECT_FALSE(stages[1].stop_axial_strain);
}

TEST(SceneFile, APathRefusesStagesItCannotRun) {
    const std::string path = scene_text("path");
    // An axial stage without a stop.
    std::string e =
        error_of(path + "[[loading.stage]]\nkind = \"oedometric\"\naxial_strain_rate = 1\n");
    EXPECT_NE(e.find("'loading.stage[2].stop_axial_strain'"), std::string::npos) << e;
    EXPECT_NE(e.find("needs a stop"), std::string::npos) << e;
    // A hydrostatic stage without its target, with its line.
    e = error_of(path + "[[loading.stage]]\nkind = \"hydrostatic\"\nstress_rate = 1e9\n");
    EXPECT_NE(e.find("missing key 'loading.stage[2].mean_stress'"), std::string::npos) << e;
    // A key of another kind of stage.
    e = error_of(path + "[[loading.stage]]\nkind = \"hydrostatic\"\nmean_stress = 1e6\n"
                        "stress_rate = 1e9\nstop_deviator = 1e6\n");
    EXPECT_NE(e.find("unknown key 'loading.stage[2].stop_deviator'"), std::string::npos) << e;
    // An unknown kind.
    e = error_of(path + "[[loading.stage]]\nkind = \"isotropic\"\n");
    EXPECT_NE(e.find("'loading.stage[2].kind' = \"isotropic\" is not one of"), std::string::npos)
        << e;
    // Stages in a loading that is not a path, and a path without any.
    e = error_of(scene_text("triaxial") +
                 "[[loading.stage]]\nkind = \"hydrostatic\"\nmean_stress = 1e6\n");
    EXPECT_NE(e.find("unknown key 'loading.stage'"), std::string::npos) << e;
    std::string empty = path;
    const auto stage = empty.find("[[loading.stage]]");
    empty.erase(stage, empty.find("\n[", stage) + 1 - stage);
    e = error_of(empty);
    EXPECT_NE(e.find("missing key 'loading.stage'"), std::string::npos) << e;
}

TEST(SceneFile, EveryBoundedKeyRefusesAValueOutsideItsRangeNamingItsLine) {
    int checked = 0;
    for (const auto& k : io::scene_keys()) {
        if (k.table == "materials" || k.table == "packing")
            continue;
        const bool number = k.kind == io::KeyKind::number || k.kind == io::KeyKind::whole_number ||
                            k.kind == io::KeyKind::number_or_auto;
        if (!number || (k.bounds.low == -INFINITY && k.bounds.high == INFINITY))
            continue;
        const double outside = k.bounds.low > -INFINITY ? k.bounds.low - 1 : k.bounds.high + 1;
        const std::string line = fmt::format("{} = {}", k.name, outside);
        const std::string text = scene_text(type_for(k), std::string(k.table), line);
        const std::string e = error_of(text);
        EXPECT_NE(e.find(fmt::format("scene.toml:{}: '{}.{}' must be", line_of(text, line),
                                     shown_table(k.table), k.name)),
                  std::string::npos)
            << line << ": " << e;
        ++checked;
    }
    EXPECT_GE(checked, 15);
}

/// A triaxial scene whose mortar has `key = value` (replacing the key's line if it has one).
std::string with_mortar(const std::string& key, const std::string& value) {
    std::string text = scene_text("triaxial");
    const auto at = text.find(key + " = ");
    if (at != std::string::npos)
        text.erase(at, text.find('\n', at) - at + 1);
    const std::string header = "[materials.mortar]\n";
    text.insert(text.find(header) + header.size(), key + " = " + value + "\n");
    return text;
}

TEST(SceneFile, EveryMaterialKeyIsReadWithItsUnitAndRange) {
    for (const auto& k : model::material_keys) {
        const std::string name(k.name);
        SCOPED_TRACE(name);
        // A value inside the range reaches the material, converted to SI.
        const double inside = k.unit == "degrees" ? 12.5 : 0.75;
        std::string text = with_mortar(name, fmt::format("{}", inside));
        if (name == "consolidation_strain")
            text = text.replace(text.find("[materials.mortar]\n"), 19,
                                "[materials.mortar]\ncompaction_onset_strain = 0.5\n");
        // The rolling resistance takes its two keys together.
        if (name == "rolling_stiffness_ratio" || name == "rolling_friction")
            text = text.replace(text.find("[materials.mortar]\n"), 19,
                                name == "rolling_friction"
                                    ? "[materials.mortar]\nrolling_stiffness_ratio = 2\n"
                                    : "[materials.mortar]\nrolling_friction = 0.2\n");
        const auto sf = parse(text);
        EXPECT_DOUBLE_EQ(sf.scene.parameters.pair[model::mortar_mortar].*k.member,
                         inside * k.unit_in_si);
        // A negative value is refused, naming the table's key and its line.
        const std::string bad = with_mortar(name, "-1");
        EXPECT_NE(error_of(bad).find(fmt::format("scene.toml:{}: 'materials.mortar.{}' must be",
                                                 line_of(bad, name + " = -1"), name)),
                  std::string::npos)
            << error_of(bad);
    }
    // A required key left out is named.
    std::string text = scene_text("triaxial");
    text.erase(text.find("softening = 2\n"), 14);
    EXPECT_NE(error_of(text).find("missing key 'materials.mortar.softening'"), std::string::npos)
        << error_of(text);
}

TEST(SceneFile, RollingResistanceNeedsBothItsKeysAndAShearSpring) {
    struct Case {
        std::string lines, expected;
    };
    const std::vector<Case> cases = {
        {"rolling_friction = 0.2\n", "set both above 0, or neither"},
        {"rolling_stiffness_ratio = 1\n", "set both above 0, or neither"},
        {"rolling_friction = 0.2\nrolling_stiffness_ratio = 1\nshear_normal_stiffness_ratio = 0\n",
         "needs a shear spring"},
    };
    for (const auto& c : cases) {
        std::string text = scene_text("triaxial");
        if (c.lines.find("shear_normal") != std::string::npos)
            text.erase(text.find("shear_normal_stiffness_ratio = "),
                       text.find('\n', text.find("shear_normal_stiffness_ratio = ")) -
                           text.find("shear_normal_stiffness_ratio = ") + 1);
        text.insert(text.find("[materials.mortar]\n") + 19, c.lines);
        const std::string e = error_of(text);
        EXPECT_NE(e.find(c.expected), std::string::npos) << c.lines << ": " << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e; // one line
    }
    // Both keys, with a shear spring: read.
    std::string text = scene_text("triaxial");
    text.insert(text.find("[materials.mortar]\n") + 19,
                "rolling_friction = 0.2\nrolling_stiffness_ratio = 1\n");
    const auto& m = parse(text).scene.parameters.pair[model::mortar_mortar];
    EXPECT_EQ(m.rolling_friction, 0.2);
    EXPECT_EQ(m.rolling_stiffness_ratio, 1.0);
}

TEST(SceneFile, InterfaceOverridesReachTheInterfaceMaterial) {
    const auto sf =
        parse(scene_text("triaxial", "interface", "softening = 7\ndegradation_factor = 2"));
    const auto& p = sf.scene.parameters;
    EXPECT_EQ(p.pair[model::interface].softening, 7);
    EXPECT_EQ(p.pair[model::interface].tensile_strength, 3.5e6 / 2);
    EXPECT_EQ(p.pair[model::mortar_mortar].softening, 2);
}

TEST(SceneFile, AnUnknownKeyInAnyTableIsRefusedWithItsLine) {
    for (const auto* table :
         {"model", "interface", "loading", "loading.stage", "stop", "numerics", "output"}) {
        const std::string type = std::string(table) == "loading.stage" ? "path" : "triaxial";
        const std::string text = scene_text(type, table, "no_such_key = 1");
        EXPECT_NE(
            error_of(text).find(fmt::format("scene.toml:{}: unknown key '{}.no_such_key'",
                                            line_of(text, "no_such_key"), shown_table(table))),
            std::string::npos)
            << error_of(text);
    }
}

TEST(SceneFile, DeeplyNestedValuesAreRefusedBeforeParsing) {
    for (int depth : {40, 1000, 100000}) {
        const std::string text =
            scene_text("triaxial", "output",
                       "snapshot_strains = " + std::string(depth, '[') + std::string(depth, ']'));
        EXPECT_NE(error_of(text).find("nested deeper than"), std::string::npos) << depth;
    }
    const std::string inline_tables =
        scene_text("triaxial", "output", "x = " + std::string(500, '{') + std::string(500, '}'));
    EXPECT_NE(error_of(inline_tables).find("nested deeper than"), std::string::npos);
    // Brackets inside strings and comments do not count.
    EXPECT_EQ(error_of(scene_text("triaxial", "model",
                                  "# " + std::string(100, '[') + "\n# \"" + std::string(100, '{'))),
              "");
}

TEST(SceneFile, DocsSceneMdShowsTheVocabulary) {
    std::ifstream in(test::source_dir() / "docs" / "scene.md");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string doc = ss.str();
    const std::string begin = "<!-- BEGIN scene-keys";
    const std::string end = "<!-- END scene-keys -->";
    const auto a = doc.find(begin);
    ASSERT_NE(a, std::string::npos);
    const auto from = doc.find('\n', a) + 1;
    const auto to = doc.find(end, from);
    ASSERT_NE(to, std::string::npos);
    EXPECT_EQ(doc.substr(from, to - from), io::scene_keys_markdown())
        << "docs/scene.md is out of date: run scripts/update-scene-doc.sh";
}

TEST(SceneFile, HugeAndNonFiniteValuesOfBoundedKeysAreRefused) {
    // 1e20 Pa of confinement, an unbounded cohesive radius (every sphere linked to every
    // other: an abort on memory) and TOML's inf and nan.
    for (const auto& [table, key] :
         {std::pair<std::string, std::string>{"loading", "confining_pressure"},
          {"model", "cohesive_radius_factor"}})
        for (const char* value : {"1e20", "inf", "-inf", "nan"}) {
            const std::string line = key + " = " + value;
            const std::string text = scene_text("triaxial", table, line);
            EXPECT_NE(error_of(text).find("'" + table + "." + key + "' must be"), std::string::npos)
                << line << ": " << error_of(text);
        }
}
