#pragma once
// The DEM result file (HDF5) read by extract-curves; its layout is documented in docs/formats.md
// "DEM result". Stresses and strains are tension positive, in SI units.
#include "dem/loading/protocol.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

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

void write_result(const std::filesystem::path& path, const ResultMetadata& meta,
                  const std::vector<loading::HistoryRecord>& history);

} // namespace tomodem::dem::io
