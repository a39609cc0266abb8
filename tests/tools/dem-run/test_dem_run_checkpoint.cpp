// SPDX-License-Identifier: GPL-3.0-or-later
// dem-run's checkpoints: a run stopped at a checkpoint (in the middle of a stage, after contact
// detection started and the neighbour lists were rebuilt; at a stage boundary; at a SIGTERM)
// and resumed ends with the history and final state of a run never stopped, bit for bit, and
// with its snapshots (.vtp files, .pvd and the result's /snapshots); a
// checkpoint resumes on another thread count to the same bits; one of another scene or packing,
// a run whose contacts resist rolling resumes with their couples;
// a truncated or a foreign file is refused with one line and exit 2. A result's final state is
// documented, and a run starts from it with --start-from (a triaxial test from a hydrostatic one's
// end).
#include "h5/file.hpp"
#include "packing/packing.hpp"
#include "test_packings.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <regex>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

// Links that break in tension and shear, so the interactions' histories (damage, shear force,
// contacts that appear) are part of the state.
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
stress_rate = 5e9
[[loading.stage]]
kind = "triaxial_compression"
axial_strain_rate = {rate}
stop_axial_strain = 4e-3
stop_at_limit_state = true

# The rate control's factor is part of the state, and so is the lead it gives the ramp.
[numerics]
max_rate_factor = 4

[output]
history_interval = 20
)";

/// The scene (with the axial strain rate `rate`, 1/s) and its packing of 4 cells³ spheres in
/// `dir`.
fs::path write_scene(const fs::path& dir, const std::string& rate = "5.0", int cells = 4) {
    packing::write_packing(dir / "packing.h5", dem::test::jittered_fcc(cells, 1e-3, 0.2, 0.25, 7),
                           "{}");
    std::string text = scene_text;
    text.replace(text.find("{rate}"), 6, rate);
    std::ofstream(dir / "scene.toml") << text;
    return dir / "scene.toml";
}

/// The datasets under `group`, by path.
std::vector<std::string> datasets_under(const h5::File& f, const std::string& group) {
    std::vector<std::string> names;
    struct Visit {
        hid_t file;
        std::string group;
        std::vector<std::string>* names;
    } visit{f.id(), group, &names};
    const auto callback = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        auto* v = static_cast<Visit*>(data);
        const std::string path = v->group + "/" + name;
        const hid_t o = H5Oopen(v->file, path.c_str(), H5P_DEFAULT);
        if (o >= 0) {
            if (H5Iget_type(o) == H5I_DATASET)
                v->names->push_back(path);
            H5Oclose(o);
        }
        return 0;
    };
    const hid_t g = H5Gopen2(f.id(), group.c_str(), H5P_DEFAULT);
    EXPECT_GE(g, 0) << group;
    H5Lvisit(g, H5_INDEX_NAME, H5_ITER_INC, callback, &visit);
    H5Gclose(g);
    return names;
}

/// Every dataset under `group` of the two files holds the same bytes (the same names too).
void expect_identical(const fs::path& a, const fs::path& b, const std::string& group) {
    const auto fa = h5::File::open_read(a), fb = h5::File::open_read(b);
    const auto names = datasets_under(fa, group);
    ASSERT_EQ(names, datasets_under(fb, group)) << group;
    ASSERT_GE(names.size(), 10u) << group;
    for (const auto& name : names) {
        ASSERT_EQ(fa.shape(name), fb.shape(name)) << name;
        if (fa.element_type(name).kind == "float") {
            const auto x = fa.read<double>(name), y = fb.read<double>(name);
            EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << name;
        } else {
            EXPECT_EQ(fa.read<std::int64_t>(name), fb.read<std::int64_t>(name)) << name;
        }
    }
}

const std::vector<std::string> one_thread = {"--threads", "1"};

/// The result resumed from `checkpoint` against the straight run's `reference`, both run with
/// the options `extra`.
void expect_resumes_to(const fs::path& scene, const fs::path& checkpoint, const fs::path& reference,
                       const std::vector<std::string>& extra = one_thread) {
    const auto resumed = checkpoint.parent_path() / (checkpoint.stem().string() + "_resumed.h5");
    std::vector<std::string> args = {scene.string(), "-o", resumed.string(), "--resume",
                                     checkpoint.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::run_tool("dem-run", args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("resumed from"), std::string::npos) << r.err;
    expect_identical(reference, resumed, "/history");
    expect_identical(reference, resumed, "/final_state");
    const auto fa = h5::File::open_read(reference), fb = h5::File::open_read(resumed);
    for (const char* a : {"stop_reason", "status"})
        EXPECT_EQ(fa.string_attribute("/", a), fb.string_attribute("/", a)) << a;
    EXPECT_EQ(fa.string_attribute("/history/stage", "ends"),
              fb.string_attribute("/history/stage", "ends"));
    for (const char* a : {"initial_time_step", "energy_balance_error_max", "confinement_error_max",
                          "unbalanced_force_ratio_max"})
        EXPECT_EQ(fa.double_attribute("/", a), fb.double_attribute("/", a)) << a;
}

/// Runs the scene to step `step`, where it writes `checkpoint`, and one step more.
void checkpoint_at(const fs::path& scene, std::int64_t step, const fs::path& checkpoint,
                   const std::vector<std::string>& extra = one_thread) {
    std::vector<std::string> args = {scene.string(),
                                     "-o",
                                     (scene.parent_path() / "stopped.h5").string(),
                                     "--checkpoint",
                                     checkpoint.string(),
                                     "--checkpoint-every",
                                     std::to_string(step),
                                     "--max-steps",
                                     std::to_string(step + 1)};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::run_tool("dem-run", args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_TRUE(fs::exists(checkpoint));
    EXPECT_TRUE(test::leftover_temporaries(scene.parent_path()).empty());
    const auto f = h5::File::open_read(checkpoint);
    EXPECT_EQ(f.string_attribute("/", "format"), "tomodem-checkpoint");
    EXPECT_EQ(f.read<std::int64_t>("/state/engine/counters/steps"),
              std::vector<std::int64_t>{step});
}

struct StraightRun {
    fs::path dir, scene, result;
    std::vector<std::int64_t> step, stage, broken;
};

/// The scene run once without stopping, in the test's scratch directory (made once per test).
const StraightRun& straight_run() {
    static const StraightRun run = [] {
        StraightRun s;
        s.dir = test::scratch_dir();
        s.scene = write_scene(s.dir);
        s.result = s.dir / "straight.h5";
        const auto r = test::run_tool(
            "dem-run", {s.scene.string(), "-o", s.result.string(), "--threads", "1"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        const auto f = h5::File::open_read(s.result);
        s.step = f.read<std::int64_t>("/history/step");
        s.stage = f.read<std::int64_t>("/history/stage");
        const auto tension = f.read<std::int64_t>("/history/links_broken_tension");
        const auto shear = f.read<std::int64_t>("/history/links_broken_shear");
        for (std::size_t i = 0; i < tension.size(); ++i)
            s.broken.push_back(tension[i] + shear[i]);
        return s;
    }();
    return run;
}

} // namespace

TEST(DemRunCheckpoint, ResumedInTheMiddleOfAStageAfterARebuildItEndsAsAStraightRun) {
    const auto& s = straight_run();
    ASSERT_FALSE(s.step.empty());
    // Links broke during the axial stage, so contacts are searched and their lists rebuilt.
    ASSERT_GT(s.broken.back(), 10) << "the scene must break links";
    // Halfway between the first broken link and the end of the run.
    std::size_t first_broken = 0;
    while (s.broken[first_broken] == 0)
        ++first_broken;
    const std::int64_t step = (s.step[first_broken] + s.step.back()) / 2 + 7; // between two rows
    const auto checkpoint = s.dir / "middle.h5";
    checkpoint_at(s.scene, step, checkpoint);
    {
        const auto f = h5::File::open_read(checkpoint);
        EXPECT_EQ(f.read<std::uint8_t>("/state/engine/neighbours/detection_active")[0], 1);
        // The lists were rebuilt since the start: their reference positions are not the
        // packing's (compared as sets: the engine orders the spheres its own way).
        const auto reference = f.read<double>("/state/engine/neighbours/reference_position");
        std::vector<std::array<double, 3>> built;
        for (std::size_t i = 0; i < reference.size(); i += 3)
            built.push_back({reference[i], reference[i + 1], reference[i + 2]});
        auto initial = packing::read_packing(s.dir / "packing.h5").position;
        std::sort(built.begin(), built.end());
        std::sort(initial.begin(), initial.end());
        EXPECT_NE(built, initial);
        EXPECT_EQ(f.read<std::int64_t>("/state/stage/index")[0], 1);
        EXPECT_TRUE(f.exists("/state/stage/limit_state_watch/step"));
        EXPECT_LT(f.shape("/history/step")[0], s.step.size());
    }
    expect_resumes_to(s.scene, checkpoint, s.result);
}

TEST(DemRunCheckpoint, ARunWithRollingResistanceResumesWithItsCouples) {
    const auto dir = test::scratch_dir();
    auto scene = write_scene(dir);
    {
        std::string text = test::read_file(scene);
        const std::string after = "contact_friction_angle = 20\n";
        text.insert(text.find(after) + after.size(),
                    "rolling_stiffness_ratio = 1\nrolling_friction = 0.2\n");
        std::ofstream(scene) << text;
    }
    const auto straight = dir / "straight.h5";
    auto r = test::run_tool("dem-run", {scene.string(), "-o", straight.string(), "--threads", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto f = h5::File::open_read(straight);
    const auto steps = f.read<std::int64_t>("/history/step");
    const auto broken = f.read<std::int64_t>("/history/links_broken_shear");
    std::size_t first_broken = 0;
    while (first_broken < broken.size() && broken[first_broken] == 0)
        ++first_broken;
    ASSERT_LT(first_broken, broken.size()) << "the scene must break links";
    // The contacts' couples are part of the state: some are loaded at the end.
    const auto couples = f.read<double>("/final_state/interactions/couple");
    EXPECT_GT(*std::max_element(couples.begin(), couples.end(),
                                [](double a, double b) { return std::abs(a) < std::abs(b); }),
              0.0);
    const auto checkpoint = dir / "rolling.h5";
    checkpoint_at(scene, (steps[first_broken] + steps.back()) / 2 + 3, checkpoint);
    expect_resumes_to(scene, checkpoint, straight);
}

TEST(DemRunCheckpoint, ResumedInTheMiddleOfARampItEndsAsAStraightRun) {
    const auto& s = straight_run();
    // Halfway through the hydrostatic ramp, which rate control has run ahead of its time by
    // then: that lead is part of the state.
    std::size_t last = 0;
    while (s.stage[last + 1] == 0)
        ++last;
    const std::int64_t step = s.step[last] / 2 + 3;
    const auto checkpoint = s.dir / "ramp.h5";
    checkpoint_at(s.scene, step, checkpoint);
    {
        const auto f = h5::File::open_read(checkpoint);
        EXPECT_EQ(f.read<std::int64_t>("/state/stage/index")[0], 0);
        EXPECT_GT(f.read<double>("/state/stage/ramp_lead")[0], 0.0);
        EXPECT_GT(f.read<double>("/state/progress/rate_factor")[0], 1.0);
    }
    expect_resumes_to(s.scene, checkpoint, s.result);
}

TEST(DemRunCheckpoint, ResumedAtAStageBoundaryItEndsAsAStraightRun) {
    const auto& s = straight_run();
    // The hydrostatic stage's last row is measured at the step it ends on.
    std::size_t last = 0;
    while (s.stage[last + 1] == 0)
        ++last;
    const std::int64_t step = s.step[last] + 1;
    const auto checkpoint = s.dir / "boundary.h5";
    checkpoint_at(s.scene, step, checkpoint);
    {
        const auto f = h5::File::open_read(checkpoint);
        EXPECT_EQ(f.read<std::int64_t>("/state/stage/index")[0], 1);
        EXPECT_EQ(f.read<std::int64_t>("/history/stage").back(), 0);
    }
    expect_resumes_to(s.scene, checkpoint, s.result);
}

TEST(DemRunCheckpoint, ASigtermWritesACheckpointThatResumesToTheSameEnd) {
    const auto dir = test::scratch_dir();
    // A slower loading, so the signal comes while the run goes on, cut short by --max-steps
    // (which a resumed run may set as it likes).
    const auto scene = write_scene(dir, "0.2");
    const std::string max_steps = "40000";
    const auto straight = dir / "straight.h5";
    auto r = test::run_tool("dem-run", {scene.string(), "-o", straight.string(), "--threads", "1",
                                        "--max-steps", max_steps, "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;

    const auto checkpoint = dir / "signal.h5";
    const std::string out = (dir / "interrupted.h5").string();
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string bin = std::string(TOMODEM_BIN_DIR) + "/dem-run";
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, STDERR_FILENO);
        ::execl(bin.c_str(), bin.c_str(), scene.c_str(), "-o", out.c_str(), "--threads", "1",
                "--max-steps", max_steps.c_str(), "--checkpoint", checkpoint.c_str(),
                static_cast<char*>(nullptr));
        ::_exit(127);
    }
    // The checkpoint's temporary is made before the run starts; the signal comes a little later.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (test::leftover_temporaries(dir).empty() && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status))
        << "the run ended before the signal: exit " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
    ASSERT_TRUE(fs::exists(checkpoint));
    EXPECT_EQ(h5::File::open_read(out).string_attribute("/", "status"), "interrupted");
    expect_resumes_to(scene, checkpoint, straight, {"--threads", "1", "--max-steps", max_steps});
}

TEST(DemRunCheckpoint, ACheckpointOfTwoThreadsResumesOnOneOrTwoToTheStraightRunsEnd) {
    // 2048 spheres, so the force pass, the sphere update and the measured sums run on both
    // threads.
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, "5.0", 8);
    const std::vector<std::string> options = {"--threads", "2", "--max-steps", "2400"};
    std::vector<std::string> args = {scene.string(), "-o", (dir / "straight.h5").string()};
    args.insert(args.end(), options.begin(), options.end());
    const auto r = test::run_tool("dem-run", args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto f = h5::File::open_read(dir / "straight.h5");
    ASSERT_GE(f.shape("/final_state/interactions/first")[0], 2048u * 6);
    const auto checkpoint = dir / "two_threads.h5";
    checkpoint_at(scene, 1607, checkpoint, {"--threads", "2"});
    expect_resumes_to(scene, checkpoint, dir / "straight.h5", options);
    expect_resumes_to(scene, checkpoint, dir / "straight.h5",
                      {"--threads", "1", "--max-steps", "2400"});
}

TEST(DemRunCheckpoint, TimedCheckpointsLeaveTheRunAsItIsAndResumeAsWell) {
    const auto& s = straight_run();
    const auto checkpoint = s.dir / "timed.h5";
    const auto run = s.dir / "timed_run.h5";
    // A few milliseconds: several checkpoints in a run, the last one somewhere in it.
    const auto r =
        test::run_tool("dem-run", {s.scene.string(), "-o", run.string(), "--threads", "1",
                                   "--checkpoint", checkpoint.string(), "--checkpoint-minutes",
                                   "1e-4", "--report", (s.dir / "timed.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream report(s.dir / "timed.json");
    const auto j = nlohmann::json::parse(report);
    EXPECT_GE(j.at("checkpoints").get<int>(), 2);
    EXPECT_GT(j.at("checkpoint_write_time_s").get<double>(), 0.0);
    ASSERT_TRUE(fs::exists(checkpoint));
    // Writing checkpoints does not change the run.
    expect_identical(s.result, run, "/history");
    expect_identical(s.result, run, "/final_state");
    expect_resumes_to(s.scene, checkpoint, s.result);
}

TEST(DemRunCheckpoint, ACheckpointOfAnotherRunOrNoneIsRefused) {
    const auto& s = straight_run();
    const auto checkpoint = s.dir / "refusals.h5";
    checkpoint_at(s.scene, 40, checkpoint);
    const auto dir = s.dir / "refusals";
    fs::create_directory(dir);

    // Another scene: a comment added.
    fs::copy_file(s.dir / "packing.h5", dir / "packing.h5");
    std::ofstream(dir / "other.toml") << test::read_file(s.scene) << "# changed\n";
    // Another packing of as many spheres.
    packing::write_packing(dir / "other_packing.h5", dem::test::jittered_fcc(4, 1e-3, 0.2, 0.25, 8),
                           "{}");
    // A checkpoint cut short, and a file that is no checkpoint.
    const std::string bytes = test::read_file(checkpoint);
    std::ofstream(dir / "truncated.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    struct Case {
        std::vector<std::string> args;
        std::string expected;
    };
    const std::vector<Case> cases = {
        {{(dir / "other.toml").string(), "--resume", checkpoint.string()}, "another scene"},
        {{s.scene.string(), "--packing", (dir / "other_packing.h5").string(), "--resume",
          checkpoint.string()},
         "another packing"},
        {{s.scene.string(), "--resume", (dir / "truncated.h5").string()}, "truncated.h5"},
        {{s.scene.string(), "--resume", s.result.string()}, "is not a dem-run checkpoint"},
        {{s.scene.string(), "--checkpoint-every", "10"}, "need --checkpoint FILE"},
        {{s.scene.string(), "--resume", checkpoint.string(), "--report", checkpoint.string()},
         "is also an output of this run"},
    };
    for (auto c : cases) {
        c.args.insert(c.args.end(), {"-o", (dir / "result.h5").string()});
        if (std::find(c.args.begin(), c.args.end(), "--threads") == c.args.end())
            c.args.insert(c.args.end(), {"--threads", "1"});
        const auto r = test::run_tool("dem-run", c.args);
        EXPECT_EQ(r.exit_code, 2) << c.expected << "\n" << r.err;
        const auto error = r.err.find("dem-run: error: ");
        ASSERT_NE(error, std::string::npos) << r.err;
        EXPECT_NE(r.err.find(c.expected, error), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find('\n', error), r.err.size() - 1) << r.err; // one line
        EXPECT_FALSE(fs::exists(dir / "result.h5")) << c.expected;
        EXPECT_TRUE(test::leftover_temporaries(dir).empty()) << c.expected;
    }
}

TEST(DemRunCheckpoint, ARunResumedFromTheCheckpointItWritesGoesOnReplacingIt) {
    // As a job restarted by its launcher runs: --checkpoint and --resume name one file.
    const auto& s = straight_run();
    const auto checkpoint = s.dir / "own.h5";
    checkpoint_at(s.scene, 60, checkpoint);
    const auto resumed = s.dir / "own_resumed.h5";
    const auto r = test::run_tool("dem-run", {s.scene.string(), "-o", resumed.string(), "--threads",
                                              "1", "--resume", checkpoint.string(), "--checkpoint",
                                              checkpoint.string(), "--checkpoint-every", "100"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_identical(s.result, resumed, "/history");
    expect_identical(s.result, resumed, "/final_state");
    // Replaced by the run's own later checkpoints, and named among the result's inputs.
    const auto f = h5::File::open_read(checkpoint);
    EXPECT_GT(f.read<std::int64_t>("/state/engine/counters/steps")[0], 60);
    EXPECT_NE(h5::File::open_read(resumed).string_attribute("/", "provenance").find("own.h5"),
              std::string::npos);
    EXPECT_TRUE(test::leftover_temporaries(s.dir).empty());
}

TEST(DemRunCheckpoint, ADamagedCheckpointIsRefusedNotFollowed) {
    const auto& s = straight_run();
    const auto checkpoint = s.dir / "sound.h5";
    checkpoint_at(s.scene, 3000, checkpoint);
    const auto dir = s.dir / "damaged";
    fs::create_directory(dir);
    // A copy of the checkpoint (every dataset, as f64 or i64) with `change` applied.
    const auto copy = [&](const std::string& name, const std::function<void(h5::File&)>& change) {
        const auto in = h5::File::open_read(checkpoint);
        auto out = h5::File::create(dir / name);
        for (const char* a : {"format", "provenance", "scene", "packing_sha256"})
            out.set_attribute("/", a, in.string_attribute("/", a));
        out.set_attribute("/", "format_version",
                          static_cast<std::int64_t>(in.double_attribute("/", "format_version")));
        for (const char* group : {"/history", "/state"})
            for (const auto& d : datasets_under(in, group)) {
                if (in.element_type(d).kind == "float")
                    out.write(d, in.read<double>(d), in.shape(d));
                else
                    out.write(d, in.read<std::int64_t>(d), in.shape(d));
            }
        change(out);
        out.close();
        return dir / name;
    };
    // The copy itself resumes (so the refusals below are the changes').
    const auto faithful = copy("faithful.h5", [](h5::File&) {});
    expect_resumes_to(s.scene, faithful, s.result);
    const auto out_of_range = copy("out_of_range.h5", [&](h5::File& f) {
        const auto path = std::string("/state/engine/interactions/second");
        auto second = h5::File::open_read(checkpoint).read<std::int64_t>(path);
        second.back() = 1000000;
        H5Ldelete(f.id(), path.c_str(), H5P_DEFAULT);
        f.write(path, second);
    });
    const auto missing = copy("missing.h5", [](h5::File& f) {
        H5Ldelete(f.id(), "/state/cell/servo_integral", H5P_DEFAULT);
    });
    for (const auto& [file, expected] : std::vector<std::pair<fs::path, std::string>>{
             {out_of_range, "not ascending pairs of spheres"},
             {missing, "/state/cell/servo_integral"}}) {
        const auto r = test::run_tool("dem-run", {s.scene.string(), "-o", (dir / "r.h5").string(),
                                                  "--resume", file.string(), "--threads", "1"});
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "r.h5"));
    }
}

/// A ParaView file's text without its provenance comment (a resumed run's is its own), and with
/// `from` (a snapshot directory's name) replaced by `to`.
std::string without_provenance(const fs::path& file, const std::string& from = "",
                               const std::string& to = "") {
    std::string text = test::read_file(file);
    const auto begin = text.find("<!-- provenance:");
    EXPECT_NE(begin, std::string::npos) << file;
    if (begin != std::string::npos)
        text.erase(begin, text.find("-->", begin) + 3 - begin);
    for (auto at = text.find(from); !from.empty() && at != std::string::npos;
         at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    return text;
}

TEST(DemRunCheckpoint, ARunWithSnapshotsResumesToTheSameSnapshots) {
    const auto& s = straight_run();
    const std::int64_t steps = s.step.back();
    const auto dir = s.dir / "snapshots";
    fs::create_directory(dir);
    fs::copy_file(s.dir / "packing.h5", dir / "packing.h5");
    const auto scene = dir / "scene.toml";
    std::ofstream(scene) << test::read_file(s.scene) << "snapshot_interval = " << steps / 6
                         << "\nsnapshot_strains = [1e-3, 2e-3]\nsnapshot_at_end = true\n";
    const auto straight = dir / "straight.h5";
    const auto r = test::run_tool(
        "dem-run", {scene.string(), "-o", straight.string(), "--threads", "1", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;

    // Between two snapshots, with snapshots before and after it.
    const std::int64_t step = steps / 2 + 7;
    const auto checkpoint = dir / "middle.h5";
    checkpoint_at(scene, step, checkpoint);
    const auto saved = h5::File::open_read(checkpoint).read<std::int64_t>("/snapshots/step");
    ASSERT_GE(saved.size(), 3u);
    expect_resumes_to(scene, checkpoint, straight);
    expect_identical(straight, dir / "middle_resumed.h5", "/snapshots");

    const auto vtp_files = [](const fs::path& d) {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(d))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    };
    const auto files = vtp_files(dir / "straight_vtp");
    ASSERT_EQ(files, vtp_files(dir / "middle_resumed_vtp"));
    EXPECT_GT(files.size(), 2 * saved.size()) << "snapshots of spheres and walls on either side";
    for (const auto& name : files)
        EXPECT_EQ(without_provenance(dir / "straight_vtp" / name),
                  without_provenance(dir / "middle_resumed_vtp" / name))
            << name;
    EXPECT_EQ(without_provenance(dir / "straight.pvd", "straight_vtp/", "middle_resumed_vtp/"),
              without_provenance(dir / "middle_resumed.pvd"));

    // A damaged list of file names may not write outside the resumed run's snapshot directory.
    const auto damaged = dir / "escaping.h5";
    fs::copy_file(checkpoint, damaged);
    {
        const hid_t f = H5Fopen(damaged.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        ASSERT_GE(f, 0);
        const char* names = "/snapshots/file_names";
        const auto bytes = h5::File::open_read(checkpoint).read<std::uint8_t>(names);
        std::string text(bytes.begin(), bytes.end());
        text.replace(0, text.find('\n'), "../step_000000001.vtp");
        H5Ldelete(f, names, H5P_DEFAULT);
        const hsize_t size = text.size();
        const hid_t space = H5Screate_simple(1, &size, nullptr);
        const hid_t d =
            H5Dcreate2(f, names, H5T_NATIVE_UINT8, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data());
        H5Dclose(d);
        H5Sclose(space);
        H5Fclose(f);
    }
    const auto refused =
        test::run_tool("dem-run", {scene.string(), "-o", (dir / "r.h5").string(), "--resume",
                                   damaged.string(), "--threads", "1"});
    EXPECT_EQ(refused.exit_code, 2) << refused.err;
    EXPECT_NE(refused.err.find("'../step_000000001.vtp' (part 0) that no snapshot has"),
              std::string::npos)
        << refused.err;
    EXPECT_FALSE(fs::exists(dir / "step_000000001.vtp"));
    EXPECT_FALSE(fs::exists(dir / "r.h5"));
}

TEST(DemRunCheckpoint, TheResultAndTheCheckpointHoldTheDocumentedFinalState) {
    const auto& s = straight_run();
    const auto checkpoint = s.dir / "documented.h5";
    checkpoint_at(s.scene, 60, checkpoint);
    const auto result = h5::File::open_read(s.result);
    const auto saved = h5::File::open_read(checkpoint);
    std::vector<std::string> names;
    const std::regex tick("`([^`]+)`");
    for (const auto& row : test::formats_doc_table("**Final state of the DEM result**"))
        for (auto it = std::sregex_iterator(row.at(0).begin(), row.at(0).end(), tick);
             it != std::sregex_iterator(); ++it) {
            const std::string name = (*it)[1];
            const auto w = name.find("<w>");
            for (int wall = 0; wall < (w == std::string::npos ? 1 : 6); ++wall)
                names.push_back(w == std::string::npos ? name
                                                       : name.substr(0, w) + std::to_string(wall) +
                                                             name.substr(w + 3));
        }
    ASSERT_GE(names.size(), 50u);
    for (const auto& name : names) {
        EXPECT_TRUE(result.exists(name)) << name << " is documented but not in the result";
        const std::string in_checkpoint =
            "/state/engine" + name.substr(std::strlen("/final_state"));
        EXPECT_TRUE(saved.exists(in_checkpoint)) << in_checkpoint;
    }
    // And nothing undocumented.
    EXPECT_EQ(datasets_under(result, "/final_state").size(), names.size());
    EXPECT_EQ(result.read<std::int64_t>("/final_state/counters/steps").at(0), s.step.back() + 1);
}

TEST(DemRunFinalState, ATriaxialTestStartsFromTheEndOfAHydrostaticOne) {
    const auto dir = test::scratch_dir();
    packing::write_packing(dir / "packing.h5", dem::test::jittered_fcc(4, 1e-3, 0.2, 0.25, 7),
                           "{}");
    const std::string text = scene_text;
    const std::string materials = text.substr(0, text.find("[loading]"));
    std::ofstream(dir / "hydrostatic.toml") << materials << R"([loading]
type = "hydrostatic"
confining_pressure = 2e6
pressure_rate = 2e10
[output]
history_interval = 20
)";
    std::ofstream(dir / "triaxial.toml") << materials << R"([loading]
type = "triaxial"
confining_pressure = 2e6
pressure_rate = 2e10
axial_strain_rate = 5.0
[stop]
axial_strain = 1e-3
[output]
history_interval = 20
)";
    const auto hydrostatic = dir / "hydrostatic.h5", triaxial = dir / "triaxial.h5";
    auto r = test::run_tool("dem-run", {(dir / "hydrostatic.toml").string(), "-o",
                                        hydrostatic.string(), "--threads", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_tool("dem-run", {(dir / "triaxial.toml").string(), "-o", triaxial.string(),
                                   "--threads", "1", "--start-from", hydrostatic.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("starting from the final state"), std::string::npos) << r.err;

    const auto h = h5::File::open_read(hydrostatic), t = h5::File::open_read(triaxial);
    // The triaxial test goes on from the hydrostatic test's end: its first row (the first
    // measured step) comes a few steps after it, with the walls where they were and the
    // confinement already there.
    const std::int64_t end = h.read<std::int64_t>("/final_state/counters/steps").at(0);
    const auto steps = t.read<std::int64_t>("/history/step");
    EXPECT_GE(steps.front(), end);
    EXPECT_LT(steps.front(), end + 20);
    EXPECT_GE(t.read<double>("/history/time").front(),
              h.read<double>("/final_state/counters/time").at(0));
    const auto walls = h.read<double>("/final_state/walls/position");
    const auto first_walls = t.read<double>("/history/wall_position");
    for (std::size_t w = 0; w < 6; ++w)
        EXPECT_NEAR(first_walls[w], walls[w], 1e-8) << w;
    const auto stress = t.read<double>("/history/stress_walls");
    for (std::size_t a = 0; a < 3; ++a)
        EXPECT_NEAR(stress[a], -2e6, 0.02e6) << a;
    // Its hydrostatic stage, from the pressure to the pressure, is a short hold before the axial
    // loading.
    const auto stage = t.read<std::int64_t>("/history/stage");
    EXPECT_LT(std::count(stage.begin(), stage.end(), 0), std::count(stage.begin(), stage.end(), 1));
    EXPECT_EQ(t.string_attribute("/", "stop_reason"), "axial_strain");

    // Another specimen's end is refused (here the same spheres under other ids).
    auto other = dem::test::jittered_fcc(4, 1e-3, 0.2, 0.25, 7);
    for (auto& id : other.id)
        id += 1000;
    packing::write_packing(dir / "other.h5", other, "{}");
    r = test::run_tool("dem-run",
                       {(dir / "triaxial.toml").string(), "--packing", (dir / "other.h5").string(),
                        "-o", (dir / "x.h5").string(), "--start-from", hydrostatic.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("not this specimen's spheres"), std::string::npos) << r.err;
    // So is an end reached in a cell of walls for a loading with free faces.
    std::ofstream(dir / "uniaxial.toml") << materials << R"([loading]
type = "uniaxial_compression"
axial_strain_rate = 5.0
[stop]
axial_strain = 1e-3
)";
    r = test::run_tool("dem-run", {(dir / "uniaxial.toml").string(), "-o", (dir / "x.h5").string(),
                                   "--start-from", hydrostatic.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("other walls or clamped platens"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "x.h5"));
}
