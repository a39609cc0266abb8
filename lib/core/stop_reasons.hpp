// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Why a loading stage or a run ended: the words dem-run writes (a result's `stop_reason`, the
// history's `ends`; docs/formats.md) and extract-curves and calibrate read back.
#include <array>
#include <string_view>

namespace tomodem::stop_reason {

inline constexpr std::string_view pressure_reached = "pressure_reached";
/// A hydrostatic hold that ran out of time before the specimen came to rest.
inline constexpr std::string_view pressure_reached_unsettled =
    "pressure_reached (hold time ended before the unbalanced force settled)";
inline constexpr std::string_view axial_strain = "axial_strain";
inline constexpr std::string_view axial_stress = "axial_stress";
inline constexpr std::string_view deviator = "deviator";
inline constexpr std::string_view post_peak_stress_fraction = "post_peak_stress_fraction";
/// The limit-state stop found the limit state.
inline constexpr std::string_view limit_state = "limit_state";
/// The limit-state stop's strain cap came first.
inline constexpr std::string_view axial_strain_cap = "axial_strain_cap";
inline constexpr std::string_view max_steps = "max_steps";
inline constexpr std::string_view interrupted = "interrupted by a signal";

inline constexpr std::array all{pressure_reached, pressure_reached_unsettled,
                                axial_strain,     axial_stress,
                                deviator,         post_peak_stress_fraction,
                                limit_state,      axial_strain_cap,
                                max_steps,        interrupted};

/// Whether a run that ended so stopped at or past its limit state on purpose, and so short of
/// its residual strength by design.
constexpr bool past_limit_by_design(std::string_view reason) {
    return reason == limit_state || reason == axial_strain_cap ||
           reason == post_peak_stress_fraction;
}

} // namespace tomodem::stop_reason
