// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The DEM result file (HDF5) read by extract-curves, and its XDMF description for ParaView; their
// layout is documented in docs/formats.md "DEM result". Stresses and strains are tension
// positive, in SI units.
#include "dem/loading/protocol.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace tomodem::h5 {
class File;
}

namespace tomodem::dem::io {

inline constexpr const char* result_format = "tomodem-result";
inline constexpr std::int64_t result_format_version = 2;

struct ResultMetadata {
    std::string provenance_json;
    std::string scene_text;
    loading::LoadingType loading = loading::LoadingType::uniaxial_compression;
    double confining_pressure = 0; // Pa, magnitude (0 when none)
    double strain_rate = 0;        // 1/s, axial
    loading::RunStatus status = loading::RunStatus::completed;
    std::string stop_reason;
    /// The stages run ("hydrostatic", "triaxial_compression (unload)", ...) and why each ended.
    std::vector<std::string> stage_names, stage_ends;
    /// Further numeric root attributes (sphere_count, cohesive_radius_factor, ...).
    std::map<std::string, double> numbers;
};

/// The spheres of one snapshot, as its .vtp holds them (dem/io/snapshots.hpp).
struct SphereSnapshot {
    std::int64_t step = 0;
    double time = 0;                                      // s
    std::vector<double> position, displacement, velocity; // [N][3], m and m/s
    std::vector<double> volume;                           // [N], m^3
    std::vector<double> stress;                           // [N][6], Pa, xx yy zz xy yz xz
};

/// Every snapshot's spheres, kept for the result when the run asks for snapshots. Spheres are
/// never reordered or removed during a run, so what does not change is stored once.
struct SphereSnapshots {
    std::vector<double> radius; // m
    std::vector<std::int64_t> id;
    std::vector<std::uint8_t> phase;
    std::vector<std::int32_t> aggregate_id;
    std::vector<SphereSnapshot> at;
};

/// Writes the result; with `snapshots` that hold any, also their /snapshots group; with
/// `final_state`, that engine's state (Engine::save) as /final_state.
void write_result(const std::filesystem::path& path, const ResultMetadata& meta,
                  const std::vector<loading::HistoryRecord>& history,
                  const SphereSnapshots* snapshots = nullptr,
                  const engine::Engine* final_state = nullptr);

/// Sets `engine` (built and prepared from the same packing, with the walls and platens of its
/// loading) to the final state of the result at `path`, so that a run continues another's end
/// under a loading of its own (LoadingProtocol::start_from_current_state). Throws InputError,
/// one line, for a file that is not a result with a final state, or one reached on other
/// spheres or with other walls or platens.
void read_final_state(const std::filesystem::path& path, engine::Engine& engine);

/// The history rows as the datasets of a result's /history group (docs/formats.md), written in
/// `group` (without its attributes), and read back exactly; read_history throws InputError for a
/// missing dataset or one whose length does not match /step.
void write_history(h5::File& f, const std::string& group,
                   const std::vector<loading::HistoryRecord>& history);
std::vector<loading::HistoryRecord> read_history(const h5::File& f, const std::string& group);

/// Throws InputError for a result file name the XDMF description cannot name: XDMF points at a
/// dataset as `file:/path`, so a ':' in the name would cut it.
void require_xdmf_nameable(const std::filesystem::path& result);

/// Writes the XDMF 2 description of a result written by write_result, whose file the
/// description names `h5_name` (relative to `xmf`): the history as one point per row, and the
/// snapshots' spheres over time when it has any. `provenance_json` goes in an XML comment.
void write_result_xdmf(const std::filesystem::path& xmf, const std::string& h5_name,
                       std::size_t history_rows, const SphereSnapshots* snapshots,
                       const std::string& provenance_json);

} // namespace tomodem::dem::io
