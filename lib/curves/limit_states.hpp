// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Limit states of a test curve, as the paper's §4-5 compare them with experiments:
//  - elastic constants from the initial slopes: E = dq/deps_a and nu = -deps_t/deps_a over a
//    stress range of the loading branch (for a hydrostatic test the bulk modulus
//    K = dp/deps_v);
//  - the limit state: the deviatoric stress peak and its strains or, for a curve without a
//    peak, the plateau (or, if the curve still hardens, the last point, with a warning);
//  - the contractancy-dilatancy transition: where the volumetric strain (compression
//    positive) stops increasing, i.e. its maximum;
//  - the residual strength after a peak.
// Strains are measured from the start of the axial loading (the end of the hydrostatic ramp
// for a triaxial test). Noisy curves are smoothed (Savitzky-Golay) before any maximum is
// taken; fits use the raw samples.
#include "curves/curve.hpp"
#include "curves/history.hpp"

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tomodem::curves {

struct FitRange {
    double from = 0.1, to = 0.4;
    /// false: fractions of the limit stress (|q| at the limit, max p for hydrostatic tests);
    /// true: absolute stresses in Pa.
    bool absolute = false;
};

/// Parses "0.1:0.4" (fractions) or "5MPa:40MPa" (absolute, any stress unit of units.hpp).
FitRange parse_fit_range(const std::string& text);

struct LimitStateOptions {
    FitRange fit_range;
    /// Smoothing window in samples (odd); 0 chooses it from the noise level of q.
    std::size_t smoothing_window = 0;
    /// A curve has a peak if it falls by at least this fraction of the peak after it, or of the
    /// confining pressure where that is larger: the servo holds the lateral stress to a fraction
    /// of it, so a smaller drop at high confinement is the servo's, not the specimen's.
    double peak_drop = 0.03;
    /// A curve without a peak has a plateau if its slope over the last plateau_tail of the
    /// loading is below this fraction of E; the plateau starts where q is within plateau_level
    /// of its maximum. The tail is a quarter, not the tenth a residual strength is judged on:
    /// a hardening curve has flat stretches of a tenth of its strain between bursts of link
    /// failures (a 50 MPa concrete test stopped on one at 2.1 % and 131 MPa; run on, it
    /// peaked at 3.7 % and 176 MPa).
    double plateau_slope = 0.05;
    double plateau_level = 0.02;
    double plateau_tail = 0.25;
    /// A limit's axial strain is only as sharp as its top: the first and last strains at which
    /// the smoothed q comes within this fraction of its maximum are reported with it (a broad
    /// 50 MPa peak of 171 MPa: 3.45 to 4.41 % in a run, 3.52 to 4.47 % in its four times slower
    /// reference, while their maxima fell at 4.02 and 3.81 %).
    double limit_band = 0.02;
    /// The volumetric strain must fall back by this fraction of its rise for a transition.
    double transition_drop = 0.02;
    /// A triaxial test's axial loading starts when the stresses reach (1 - this) x sigma_c.
    double confinement_tolerance = 0.02;
};

/// One point of a curve, strains from the start of the axial loading, stresses in Pa.
struct StatePoint {
    std::size_t row = 0;
    double eps_a = 0, eps_t = 0, eps_v = 0;
    double sigma_a = 0, sigma_l = 0, p = 0, q = 0;
};

enum class LimitKind { peak, plateau, end_of_history, maximum_pressure };
const char* limit_kind_name(LimitKind kind);
/// A deviatoric test's limit state itself (a peak or a plateau), not a lower bound at the end of
/// its history.
inline bool limit_reached(LimitKind kind) {
    return kind == LimitKind::peak || kind == LimitKind::plateau;
}

struct ElasticFit {
    double young_modulus_pa = 0, poisson_ratio = 0; // deviatoric tests
    double bulk_modulus_pa = 0;                     // hydrostatic tests
    double r2_stress = 0, r2_poisson = 0;
    double from_pa = 0, to_pa = 0; // the stress range fitted (|q|, or p)
    std::size_t points = 0;
};

struct LimitStates {
    Loading loading = Loading::uniaxial_compression;
    double confining_pressure_pa = 0;
    std::size_t loading_start_row = 0;
    std::size_t smoothing_window = 1;
    std::optional<ElasticFit> elastic; // empty if too few points in the fitting range
    LimitKind limit_kind = LimitKind::end_of_history;
    StatePoint limit;
    /// The first and last axial strains at which q comes within limit_band of its maximum, for
    /// a peak or a plateau; empty otherwise.
    std::optional<std::pair<double, double>> limit_band_eps_a;
    /// The largest raw sample of q (p for hydrostatic tests): how far smoothing moved the peak.
    double raw_maximum = 0;
    std::optional<StatePoint> transition; // compression tests with a contractant phase
    std::optional<StatePoint> residual;   // after a peak
    bool residual_stabilised = false;     // the curve is flat at the end of the history
    /// Largest departure of the lateral stress from sigma_c once q exceeds
    /// confinement_tolerance x sigma_c (triaxial tests), as a fraction of sigma_c.
    double lateral_stress_deviation = 0;
    std::vector<std::string> warnings;
};

LimitStates find_limit_states(const TestHistory& history, const Curve& curve,
                              const LimitStateOptions& options);

/// JSON object with unit-suffixed keys (MPa, GPa, dimensionless strains).
nlohmann::json to_json(const LimitStates& states, const FitRange& range);
/// A point's row, strains and stresses (MPa).
nlohmann::json to_json(const StatePoint& point);

} // namespace tomodem::curves
