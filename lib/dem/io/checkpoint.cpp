// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/io/checkpoint.hpp"

#include "core/error.hpp"
#include "dem/engine/state_io.hpp"
#include "dem/io/result_file.hpp"
#include "h5/file.hpp"

#include <fmt/format.h>

namespace tomodem::dem::io {

void write_checkpoint(const std::filesystem::path& path, const std::string& provenance_json,
                      const CheckpointIdentity& identity, const loading::LoadingProtocol& protocol,
                      const std::vector<loading::HistoryRecord>& history,
                      const SnapshotWriter* snapshots) {
    auto f = h5::File::create(path);
    f.set_attribute("/", "format", std::string(checkpoint_format));
    f.set_attribute("/", "format_version", checkpoint_format_version);
    f.set_attribute("/", "provenance", provenance_json);
    f.set_attribute("/", "scene", identity.scene_text);
    f.set_attribute("/", "packing_sha256", identity.packing_sha256);
    write_history(f, "/history", history);
    protocol.save(engine::StateWriter(f, "/state"));
    if (snapshots)
        snapshots->save(engine::StateWriter(f, "/snapshots"));
    f.close();
}

std::vector<loading::HistoryRecord> read_checkpoint(const std::filesystem::path& path,
                                                    const CheckpointIdentity& identity,
                                                    loading::LoadingProtocol& protocol,
                                                    SnapshotWriter* snapshots) {
    const std::string name = "checkpoint '" + path.string() + "'";
    try {
        const auto f = h5::File::open_read(path);
        if (!f.has_attribute("/", "format") ||
            f.string_attribute("/", "format") != checkpoint_format)
            throw InputError(name + " is not a dem-run checkpoint (no format = \"" +
                             checkpoint_format + "\")");
        if (f.double_attribute("/", "format_version") != checkpoint_format_version)
            throw InputError(fmt::format("{} has format version {}; this dem-run reads version {}",
                                         name, f.double_attribute("/", "format_version"),
                                         checkpoint_format_version));
        if (f.string_attribute("/", "scene") != identity.scene_text)
            throw InputError(name + " was written for another scene (its scene text differs)");
        if (f.string_attribute("/", "packing_sha256") != identity.packing_sha256)
            throw InputError(name + " was written for another packing (its SHA-256 differs)");
        auto history = read_history(f, "/history");
        protocol.restore(engine::StateReader(f, "/state"));
        // The scene decides whether a run takes snapshots, so only a damaged file disagrees.
        if (f.exists("/snapshots") != (snapshots != nullptr))
            throw InputError(name + (snapshots
                                         ? " holds no snapshots, though the scene asks for them"
                                         : " holds snapshots the scene does not ask for"));
        if (snapshots)
            snapshots->restore(engine::StateReader(f, "/snapshots"),
                               protocol.engine().particles().size());
        return history;
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        // A state cut short or damaged: whatever failed, the file is at fault.
        throw InputError(name + " is incomplete or damaged: " + e.what());
    }
}

} // namespace tomodem::dem::io
