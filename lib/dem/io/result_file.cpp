#include "dem/io/result_file.hpp"

#include "h5/file.hpp"

namespace tomodem::dem::io {

void write_result(const std::filesystem::path& path, const ResultMetadata& meta,
                  const std::vector<loading::HistoryRecord>& h) {
    auto f = h5::File::create(path);
    f.set_attribute("/", "format", std::string(result_format));
    f.set_attribute("/", "format_version", result_format_version);
    f.set_attribute("/", "provenance", meta.provenance_json);
    f.set_attribute("/", "scene", meta.scene_text);
    f.set_attribute("/", "loading", std::string(loading::loading_name(meta.loading)));
    f.set_attribute("/", "axial_axis", std::int64_t{2});
    f.set_attribute("/", "confining_pressure", meta.confining_pressure);
    f.set_attribute("/", "strain_rate", meta.strain_rate);
    f.set_attribute("/", "status", std::string(loading::status_name(meta.status)));
    f.set_attribute("/", "stop_reason", meta.stop_reason);
    f.set_attribute("/", "sign_convention", std::string("tension positive"));
    f.set_attribute("/", "voigt_order", std::string("xx yy zz yz xz xy"));
    for (const auto& [name, value] : meta.numbers)
        f.set_attribute("/", name, value);

    const std::size_t t = h.size();
    auto column = [&](auto get) {
        using T = decltype(get(h[0]));
        std::vector<T> v;
        v.reserve(t);
        for (const auto& r : h)
            v.push_back(get(r));
        return v;
    };
    auto six = [&](auto get) {
        std::vector<double> v;
        v.reserve(6 * t);
        for (const auto& r : h)
            for (double x : get(r))
                v.push_back(x);
        return v;
    };
    using R = loading::HistoryRecord;
    f.create_group("/history/energy");
    f.write("/history/step", column([](const R& r) { return r.step; }));
    f.write("/history/time", column([](const R& r) { return r.time; }), "s");
    f.write("/history/time_step", column([](const R& r) { return r.time_step; }), "s");
    f.write("/history/phase",
            column([](const R& r) { return static_cast<std::int64_t>(r.phase); }));
    f.set_attribute("/history/phase", "codes",
                    std::string("0 hydrostatic ramp and hold, 1 axial loading"));
    const auto joined = [](const std::vector<std::string>& v) {
        std::string out;
        for (const auto& x : v)
            out += (out.empty() ? "" : "; ") + x;
        return out;
    };
    f.write("/history/stage", column([](const R& r) { return std::int64_t{r.stage}; }));
    f.set_attribute("/history/stage", "kinds", joined(meta.stage_names));
    f.set_attribute("/history/stage", "ends", joined(meta.stage_ends));
    f.write("/history/strain_gauges", six([](const R& r) { return r.strain_gauges; }), {t, 6}, "1");
    f.set_attribute("/history/strain_gauges", "measure",
                    std::string("least-squares homogeneous strain of the spheres farther than "
                                "the gauge margin from every face (the specimen's middle)"));
    f.write("/history/strain_platens", six([](const R& r) { return r.strain_platens; }), {t, 6},
            "1");
    f.set_attribute("/history/strain_platens", "measure",
                    std::string("from the positions of the walls or clamped layers (the fitted "
                                "strain of all spheres on an axis with free faces)"));
    f.write("/history/stress_walls", six([](const R& r) { return r.stress_walls; }), {t, 6}, "Pa");
    f.write("/history/stress_internal", six([](const R& r) { return r.stress_internal; }), {t, 6},
            "Pa");
    f.write("/history/wall_position", six([](const R& r) { return r.wall_position; }), {t, 6}, "m");
    f.set_attribute("/history/wall_position", "order", std::string("x- x+ y- y+ z- z+"));
    f.write("/history/unbalanced_force_ratio",
            column([](const R& r) { return r.unbalanced_force_ratio; }), "1");
    f.write("/history/energy/boundary_work", column([](const R& r) { return r.boundary_work; }),
            "J");
    f.write("/history/energy/elastic", column([](const R& r) { return r.elastic; }), "J");
    f.write("/history/energy/damping", column([](const R& r) { return r.damping; }), "J");
    f.write("/history/energy/friction", column([](const R& r) { return r.friction; }), "J");
    f.write("/history/energy/fracture", column([](const R& r) { return r.fracture; }), "J");
    f.write("/history/energy/compaction", column([](const R& r) { return r.compaction; }), "J");
    f.write("/history/energy/kinetic", column([](const R& r) { return r.kinetic; }), "J");
    f.write("/history/links_intact", column([](const R& r) { return r.links_intact; }));
    f.write("/history/links_broken_tension",
            column([](const R& r) { return r.links_broken_tension; }));
    f.write("/history/links_broken_shear", column([](const R& r) { return r.links_broken_shear; }));
    f.write("/history/contacts", column([](const R& r) { return r.contacts; }));
    f.close();
}

} // namespace tomodem::dem::io
