// SPDX-License-Identifier: GPL-3.0-or-later
// dem-run's checkpoint reader (io/checkpoint.hpp) on damaged copies of one valid checkpoint: a
// small run with broken links, contacts and snapshots writes it once; each input then deletes,
// resizes, reshapes, retypes or overwrites some of its datasets, and the copy is resumed. The
// reader must refuse what it cannot restore with an InputError; a state it accepts must run on
// for a few steps without a fault (it may go unstable: that is the run's own runtime error).
// The checkpoint's 150-odd datasets and identity checks are too deep for the vocabulary-driven
// files of the other HDF5 harnesses.
#include "dem/io/checkpoint.hpp"
#include "dem/io/scene_file.hpp"
#include "dem/simulation.hpp"
#include "fuzz_support.hpp"
#include "h5/file.hpp"
#include "packing/packing.hpp"

#include <cmath>
#include <hdf5.h>
#include <omp.h>
#include <random>
#include <variant>

namespace {

using namespace tomodem;

const char* scene_text = R"([packing]
file = "packing.h5"

[materials.mortar]
density = 2250
micro_young_modulus = 18e9
shear_normal_stiffness_ratio = 0.2
tensile_strength = 2e6
softening = 2
cohesion = 5e6
link_friction_angle = 30
contact_friction_angle = 20

[loading]
type = "path"
[[loading.stage]]
kind = "hydrostatic"
mean_stress = 2e6
stress_rate = 2e10
[[loading.stage]]
kind = "triaxial_compression"
axial_strain_rate = 20.0
stop_axial_strain = 4e-3
stop_at_limit_state = true

[output]
history_interval = 20
snapshot_interval = 300
)";

constexpr std::int64_t checkpoint_step = 1500;
constexpr std::int64_t steps_after_resume = 20;

using Values =
    std::variant<std::vector<double>, std::vector<float>, std::vector<std::int64_t>,
                 std::vector<std::int32_t>, std::vector<std::uint32_t>, std::vector<std::uint8_t>>;

struct Dataset {
    std::string path;
    std::vector<std::size_t> dims;
    Values values;
};

/// 3 × 3 × 3 face-centred cubic cells of spheres of radius about r, jittered: 108 spheres.
packing::Packing lattice() {
    const double r = 1e-3, a = 2 * std::sqrt(2.0) * r;
    constexpr int cells = 3;
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> jitter(-0.1 * r, 0.1 * r), spread(0.85 * r, r);
    packing::Packing p;
    const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = 0; i < cells; ++i)
        for (int j = 0; j < cells; ++j)
            for (int k = 0; k < cells; ++k)
                for (const auto& b : basis)
                    p.add({(i + b[0] + 0.25) * a + jitter(random),
                           (j + b[1] + 0.25) * a + jitter(random),
                           (k + b[2] + 0.25) * a + jitter(random)},
                          spread(random));
    p.phase.assign(p.size(), 1);
    p.box.max = {cells * a, cells * a, cells * a};
    return p;
}

struct Setup {
    std::filesystem::path packing_path = fuzz::input_path("packing.h5");
    dem::io::SceneFile scene;
    packing::Packing packing = lattice();
    dem::io::CheckpointIdentity identity;
    std::vector<std::pair<std::string, std::string>> text_attributes;
    std::vector<std::pair<std::string, std::int64_t>> integer_attributes;
    std::vector<Dataset> datasets;

    Setup() {
        omp_set_num_threads(1);
        packing::write_packing(packing_path, packing, "{}");
        scene = dem::io::parse_scene(scene_text, "fuzz.toml", packing_path.parent_path());
        identity = {scene.text, "sha"};
        const auto checkpoint = fuzz::input_path("checkpoint.h5");
        auto sim = start(checkpoint_step + 1);
        dem::io::SnapshotWriter snapshots(snapshot_directory(), "vtp", "{}");
        dem::loading::RunCallbacks cb;
        std::vector<dem::loading::HistoryRecord> history;
        cb.history = [&](const dem::loading::HistoryRecord& r) { history.push_back(r); };
        cb.snapshot = [&](const dem::engine::Engine& e, const dem::loading::HistoryRecord& r) {
            snapshots.write(e, *sim.model, r, 1.0);
        };
        cb.checkpoint = [&](bool) {
            if (sim.engine->steps() == checkpoint_step)
                dem::io::write_checkpoint(checkpoint, "{}", identity, *sim.protocol, history,
                                          &snapshots);
        };
        sim.protocol->run(scene.scene.output, cb);
        read(checkpoint);
    }

    static std::filesystem::path snapshot_directory() {
        const auto d = fuzz::input_path("vtp");
        std::filesystem::create_directories(d);
        return d;
    }

    /// A simulation of the scene, prepared, that stops after `max_steps`.
    dem::Simulation start(std::int64_t max_steps) const {
        auto scene_copy = scene.scene;
        scene_copy.loading.max_steps = max_steps;
        auto sim = dem::prepare(scene_copy, packing);
        sim.engine->prepare();
        return sim;
    }

    void read(const std::filesystem::path& path) {
        const auto f = h5::File::open_read(path);
        for (const char* a : {"format", "provenance", "scene", "packing_sha256"})
            text_attributes.emplace_back(a, f.string_attribute("/", a));
        integer_attributes.emplace_back(
            "format_version", static_cast<std::int64_t>(f.double_attribute("/", "format_version")));
        struct Visit {
            const h5::File* file;
            std::vector<Dataset>* datasets;
        } visit{&f, &datasets};
        H5Lvisit(
            f.id(), H5_INDEX_NAME, H5_ITER_INC,
            [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
                auto* v = static_cast<Visit*>(data);
                const std::string path = std::string("/") + name;
                const hid_t o = H5Oopen(v->file->id(), path.c_str(), H5P_DEFAULT);
                const bool dataset = H5Iget_type(o) == H5I_DATASET;
                H5Oclose(o);
                if (dataset)
                    v->datasets->push_back(read_dataset(*v->file, path));
                return 0;
            },
            &visit);
    }

    static Dataset read_dataset(const h5::File& f, const std::string& path) {
        Dataset d{path, f.shape(path), {}};
        const auto type = f.element_type(path);
        if (type.kind == "float")
            d.values = type.bytes == 8 ? Values(f.read<double>(path)) : f.read<float>(path);
        else if (type.kind == "int")
            d.values =
                type.bytes == 8 ? Values(f.read<std::int64_t>(path)) : f.read<std::int32_t>(path);
        else
            d.values =
                type.bytes == 4 ? Values(f.read<std::uint32_t>(path)) : f.read<std::uint8_t>(path);
        return d;
    }
};

template <class T> T fuzzed_value(FuzzedDataProvider& in) {
    if constexpr (std::is_floating_point_v<T>)
        return static_cast<T>(fuzz::fuzzed_double(in));
    else
        return fuzz::fuzzed_integer<T>(in);
}

/// One damage to `d`: false if it is to be deleted.
bool damage(FuzzedDataProvider& in, Dataset& d) {
    switch (in.ConsumeIntegralInRange(0, 4)) {
    case 0:
        return false;
    case 1: { // another length, the values kept where they were
        const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(0, 2 * 8);
        std::visit([&](auto& v) { v.resize(n, v.empty() ? 0 : v.back()); }, d.values);
        d.dims = {n};
        return true;
    }
    case 2: { // another shape of the same values
        const std::size_t n = std::visit([](const auto& v) { return v.size(); }, d.values);
        const std::size_t columns = in.ConsumeIntegralInRange<std::size_t>(1, 6);
        if (n % columns == 0)
            d.dims = {n / columns, columns};
        else
            d.dims = {n};
        return true;
    }
    case 3: { // another element type
        std::vector<double> as_double;
        std::visit([&](const auto& v) { as_double.assign(v.begin(), v.end()); }, d.values);
        if (std::holds_alternative<std::vector<double>>(d.values)) {
            std::vector<std::int64_t> as_integer;
            for (const double x : as_double)
                as_integer.push_back(std::abs(x) < 9e18 ? static_cast<std::int64_t>(x) : -1);
            d.values = as_integer;
        } else
            d.values = as_double;
        return true;
    }
    default: // values of its own, at chosen places
        std::visit(
            [&](auto& v) {
                using T = typename std::decay_t<decltype(v)>::value_type;
                for (int k = in.ConsumeIntegralInRange(1, 8); k > 0 && !v.empty(); --k)
                    v[in.ConsumeIntegralInRange<std::size_t>(0, v.size() - 1)] =
                        fuzzed_value<T>(in);
            },
            d.values);
        return true;
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const Setup setup;
    FuzzedDataProvider in(data, size);
    std::vector<Dataset> datasets = setup.datasets;
    std::vector<bool> kept(datasets.size(), true);
    for (int k = in.ConsumeIntegralInRange(1, 4); k > 0; --k) {
        const auto i = in.ConsumeIntegralInRange<std::size_t>(0, datasets.size() - 1);
        kept[i] = damage(in, datasets[i]);
    }
    const auto copy = fuzz::input_path("damaged.h5");
    {
        auto f = h5::File::create(copy);
        for (const auto& [name, value] : setup.text_attributes)
            f.set_attribute("/", name, value);
        for (const auto& [name, value] : setup.integer_attributes)
            f.set_attribute("/", name, value);
        for (std::size_t i = 0; i < datasets.size(); ++i)
            if (kept[i])
                std::visit([&](const auto& v) { f.write(datasets[i].path, v, datasets[i].dims); },
                           datasets[i].values);
        f.close();
    }

    auto sim = setup.start(checkpoint_step + steps_after_resume);
    dem::io::SnapshotWriter snapshots(Setup::snapshot_directory(), "vtp", "{}");
    bool restored = false;
    fuzz::expect_only_input_errors([&] {
        dem::io::read_checkpoint(copy, setup.identity, *sim.protocol, &snapshots);
        restored = true;
    });
    if (restored) {
        try {
            sim.protocol->run(setup.scene.scene.output, {});
        } catch (const InputError&) {
        } catch (const std::runtime_error&) {
            // A state that restores may still go unstable, as any run may.
        }
    }
    return 0;
}
