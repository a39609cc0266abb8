// SPDX-License-Identifier: GPL-3.0-or-later
// synthetic-result: writes a dem-run result with a known curve (tests/curves/synthetic_result.hpp),
// so the curve and figure stages of the pipelines can be run and tested without dem-run.
#include "cli/tool.hpp"
#include "synthetic_result.hpp"

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool("synthetic-result", "Write a synthetic dem-run result with a known curve.");
    test::SyntheticTest s;
    std::string output, loading = "triaxial", shape = "peak";
    double confinement_mpa = 50, peak_mpa = 150, noise_mpa = 0;
    auto& app = tool.app();
    app.add_option("-o,--output", output, "Result file (.h5)")->required();
    app.add_option("--loading", loading)->capture_default_str();
    app.add_option("--confinement-mpa", confinement_mpa)->capture_default_str();
    app.add_option("--peak-mpa", peak_mpa, "Peak (or plateau) deviatoric stress, MPa")
        ->capture_default_str();
    app.add_option("--shape", shape, "peak, plateau or hardening")
        ->check(CLI::IsMember({"peak", "plateau", "hardening"}))
        ->capture_default_str();
    app.add_option("--noise-mpa", noise_mpa, "Stress noise, MPa")->capture_default_str();
    app.add_option("--samples", s.loading_samples)->capture_default_str();
    double young_gpa = s.young_modulus_pa / 1e9;
    app.add_option("--young-gpa", young_gpa, "Young's modulus, GPa")->capture_default_str();
    return tool.run(argc, argv, [&](cli::Run&) {
        s.loading = curves::parse_loading(loading);
        s.confining_pressure_pa =
            s.loading == curves::Loading::triaxial ? confinement_mpa * 1e6 : 0.0;
        s.peak_q_pa = peak_mpa * 1e6;
        s.shape = shape == "peak"      ? test::CurveShape::peak
                  : shape == "plateau" ? test::CurveShape::plateau
                                       : test::CurveShape::hardening;
        s.stress_noise_pa = noise_mpa * 1e6;
        s.young_modulus_pa = young_gpa * 1e9;
        test::write_synthetic_result(output, s);
    });
}
