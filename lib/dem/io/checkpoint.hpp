// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The checkpoint of a dem-run (docs/formats.md "DEM checkpoint"): the complete state of a run
// between two steps (LoadingProtocol::save: spheres, interactions, walls, servo, counters,
// stage and stop bookkeeping) and the history rows written so far, so that a run resumed from
// it ends with the same history and final state, bit for bit, as one never stopped; with the
// snapshots written so far when the run takes any (SnapshotWriter::save). It records
// what the run was made of (scene text, packing hash) and is refused for any
// other.
#include "dem/io/snapshots.hpp"
#include "dem/loading/protocol.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace tomodem::dem::io {

inline constexpr const char* checkpoint_format = "tomodem-checkpoint";
inline constexpr std::int64_t checkpoint_format_version = 1;

/// What a resumed run must share with the run that wrote the checkpoint. Not the thread count:
/// the results do not depend on it (engine/chunked_sums.hpp).
struct CheckpointIdentity {
    std::string scene_text;     // the scene file as read
    std::string packing_sha256; // of the packing file
};

void write_checkpoint(const std::filesystem::path& path, const std::string& provenance_json,
                      const CheckpointIdentity& identity, const loading::LoadingProtocol& protocol,
                      const std::vector<loading::HistoryRecord>& history,
                      const SnapshotWriter* snapshots = nullptr);

/// Restores `protocol` (built from the same scene and packing, its engine prepared) from the
/// checkpoint at `path` and returns the history rows written before it; restores `snapshots`,
/// the run's writer when it takes snapshots, too. Throws InputError, one line, for a file that
/// is not a complete checkpoint or one of another scene or packing.
std::vector<loading::HistoryRecord> read_checkpoint(const std::filesystem::path& path,
                                                    const CheckpointIdentity& identity,
                                                    loading::LoadingProtocol& protocol,
                                                    SnapshotWriter* snapshots = nullptr);

} // namespace tomodem::dem::io
