#include "dem/io/scene_file.hpp"

#include "core/error.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <sstream>
#include <toml.hpp>

namespace tomodem::dem::io {

namespace {

/// A table of the scene: typed access by key, with every key it was asked for remembered so
/// finish() can reject the others.
class Table {
public:
    Table(const toml::value* v, std::string path, const std::string& file)
        : v_(v), path_(std::move(path)), file_(file) {}

    bool present() const { return v_ != nullptr; }
    int line() const { return v_ ? static_cast<int>(v_->location().line()) : 0; }

    bool has(const std::string& key) {
        known_.insert(key);
        return v_ && v_->as_table().count(key) > 0;
    }

    Table table(const std::string& key) {
        if (!has(key))
            return Table(nullptr, name(key), file_);
        const auto& v = v_->as_table().at(key);
        if (!v.is_table())
            fail(v, fmt::format("'{}' must be a table", name(key)));
        return Table(&v, name(key), file_);
    }

    std::optional<double> number(const std::string& key) {
        if (!has(key))
            return std::nullopt;
        const auto& v = at(key);
        if (v.is_integer())
            return static_cast<double>(v.as_integer());
        if (v.is_floating())
            return v.as_floating();
        fail(v, fmt::format("'{}' must be a number", name(key)));
    }

    double required_number(const std::string& key, const std::string& unit) {
        if (auto x = number(key))
            return *x;
        missing(key, unit);
    }

    /// A number or the string "auto" (nullopt).
    std::optional<double> number_or_auto(const std::string& key, std::optional<double> fallback) {
        if (!has(key))
            return fallback;
        const auto& v = at(key);
        if (v.is_string() && v.as_string().str == "auto")
            return std::nullopt;
        if (v.is_string())
            fail(v, fmt::format("'{}' must be a number or \"auto\"", name(key)));
        return number(key);
    }

    std::optional<std::string> string(const std::string& key) {
        if (!has(key))
            return std::nullopt;
        const auto& v = at(key);
        if (!v.is_string())
            fail(v, fmt::format("'{}' must be a string", name(key)));
        return v.as_string().str;
    }

    std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                       std::optional<std::string> fallback) {
        auto s = string(key);
        if (!s) {
            if (fallback)
                return *fallback;
            missing(key, "one of " + join(allowed));
        }
        if (std::find(allowed.begin(), allowed.end(), *s) == allowed.end())
            fail(at(key),
                 fmt::format("'{}' = \"{}\" is not one of {}", name(key), *s, join(allowed)));
        return *s;
    }

    std::optional<bool> boolean(const std::string& key) {
        if (!has(key))
            return std::nullopt;
        const auto& v = at(key);
        if (!v.is_boolean())
            fail(v, fmt::format("'{}' must be true or false", name(key)));
        return v.as_boolean();
    }

    std::vector<double> numbers(const std::string& key) {
        if (!has(key))
            return {};
        const auto& v = at(key);
        if (!v.is_array())
            fail(v, fmt::format("'{}' must be an array of numbers", name(key)));
        std::vector<double> out;
        for (const auto& x : v.as_array()) {
            if (x.is_integer())
                out.push_back(static_cast<double>(x.as_integer()));
            else if (x.is_floating())
                out.push_back(x.as_floating());
            else
                fail(x, fmt::format("'{}' must be an array of numbers", name(key)));
        }
        return out;
    }

    /// Checks a value against a condition, naming the key and its line.
    void require(const std::string& key, bool ok, const std::string& what) {
        if (!ok)
            fail(at(key), fmt::format("'{}' {}", name(key), what));
    }

    /// Rejects keys nobody asked for, in file order.
    void finish() const {
        if (!v_)
            return;
        const toml::value* first = nullptr;
        std::string first_key;
        for (const auto& [k, v] : v_->as_table())
            if (!known_.count(k) && (!first || v.location().line() < first->location().line())) {
                first = &v;
                first_key = k;
            }
        if (first)
            fail(*first,
                 fmt::format("unknown key '{}'{}", name(first_key),
                             known_.empty() ? ""
                                            : " (expected one of " +
                                                  join({known_.begin(), known_.end()}) + ")"));
    }

    std::string name(const std::string& key) const {
        return path_.empty() ? key : path_ + "." + key;
    }

    [[noreturn]] void fail(const toml::value& v, const std::string& message) const {
        throw InputError(fmt::format("{}:{}: {}", file_, v.location().line(), message));
    }

    [[noreturn]] void missing(const std::string& key, const std::string& expected) const {
        // A misspelt key is the likely cause: name it rather than the key it stands for.
        if (v_)
            for (const auto& [k, v] : v_->as_table())
                if (!known_.count(k) &&
                    edit_distance(k, key) <= std::max<std::size_t>(2, key.size() / 4))
                    fail(v, fmt::format("unknown key '{}' (did you mean '{}'?)", name(k), key));
        if (v_)
            throw InputError(fmt::format("{}: missing key '{}' ({}) in table [{}] at line {}",
                                         file_, name(key), expected, path_, line()));
        throw InputError(fmt::format("{}: missing key '{}' ({}); the table [{}] is missing", file_,
                                     name(key), expected, path_));
    }

private:
    const toml::value& at(const std::string& key) const { return v_->as_table().at(key); }
    static std::size_t edit_distance(const std::string& a, const std::string& b) {
        std::vector<std::size_t> row(b.size() + 1);
        for (std::size_t j = 0; j <= b.size(); ++j)
            row[j] = j;
        for (std::size_t i = 1; i <= a.size(); ++i) {
            std::size_t diagonal = row[0];
            row[0] = i;
            for (std::size_t j = 1; j <= b.size(); ++j) {
                const std::size_t up = row[j];
                row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
                diagonal = up;
            }
        }
        return row[b.size()];
    }
    static std::string join(const std::vector<std::string>& v) {
        std::string s;
        for (const auto& x : v)
            s += (s.empty() ? "" : ", ") + x;
        return s;
    }

    const toml::value* v_;
    std::string path_;
    const std::string& file_;
    std::set<std::string> known_;
};

double degrees(double d) {
    return d * M_PI / 180.0;
}

/// The material keys shared by [materials.*] and [interface] (the latter all optional).
void read_material(Table& t, model::InteractionMaterial& m, bool required) {
    auto get = [&](const std::string& key, double& out, const std::string& unit) {
        if (auto x = t.number(key))
            out = *x;
        else if (required)
            t.missing(key, unit);
    };
    get("micro_young_modulus", m.micro_young_modulus, "E_micro, Pa");
    get("shear_normal_stiffness_ratio", m.shear_normal_stiffness_ratio, "K_S/K_N");
    get("tensile_strength", m.tensile_strength, "T, Pa");
    get("softening", m.softening, "zeta");
    get("cohesion", m.cohesion, "C0, Pa");
    double phi_i = m.link_friction_angle * 180 / M_PI,
           phi_c = m.contact_friction_angle * 180 / M_PI;
    get("link_friction_angle", phi_i, "phi_i, degrees");
    get("contact_friction_angle", phi_c, "phi_c, degrees");
    m.link_friction_angle = degrees(phi_i);
    m.contact_friction_angle = degrees(phi_c);
    if (auto x = t.number("residual_cohesion"))
        m.residual_cohesion = *x;
    if (auto x = t.number("compaction_onset_strain"))
        m.compaction_onset_strain = *x;
    if (auto x = t.number("consolidation_strain"))
        m.consolidation_strain = *x;
    if (auto x = t.number("compaction_stiffness_ratio"))
        m.compaction_stiffness_ratio = *x;
    if (auto x = t.number("consolidation_stiffness_ratio"))
        m.consolidation_stiffness_ratio = *x;
}

} // namespace

SceneFile parse_scene(const std::string& text, const std::string& file,
                      const std::filesystem::path& base) {
    toml::value root;
    try {
        std::istringstream in(text);
        root = toml::parse(in, file);
    } catch (const toml::exception& e) {
        std::string what = e.what();
        what = what.substr(0, what.find('\n'));
        if (what.rfind("[error] ", 0) == 0)
            what = what.substr(8);
        throw InputError(fmt::format("{}:{}: {}", file, e.location().line(), what));
    }
    SceneFile out;
    out.text = text;
    Scene& s = out.scene;
    Table top(&root, "", file);

    Table packing = top.table("packing");
    if (auto f = packing.string("file")) {
        out.packing_path = std::filesystem::path(*f);
        if (out.packing_path.is_relative())
            out.packing_path = base / out.packing_path;
        s.packing_file = out.packing_path.string();
    }
    packing.finish();

    Table model_t = top.table("model");
    const auto lambda = model_t.number_or_auto("cohesive_radius_factor", std::nullopt);
    if (lambda) {
        model_t.require("cohesive_radius_factor", *lambda >= 1, "must be >= 1 or \"auto\"");
        s.cohesive_radius_factor = lambda;
    }
    const auto reading =
        model_t.choice("c1_reading", {"contact_cohesion", "bilinear_link"}, "contact_cohesion");
    s.parameters.cohesion_reading = reading == "bilinear_link"
                                        ? laws::CohesionReading::bilinear_link
                                        : laws::CohesionReading::contact_cohesion;
    model_t.finish();

    Table materials = top.table("materials");
    if (!materials.present())
        materials.missing("mortar", "a table of mortar micro-parameters");
    Table mortar_t = materials.table("mortar");
    if (!mortar_t.present())
        materials.missing("mortar", "a table of mortar micro-parameters");
    model::InteractionMaterial mortar, aggregate;
    read_material(mortar_t, mortar, true);
    s.specimen.density[model::phase_mortar] = mortar_t.required_number("density", "kg/m^3");
    s.specimen.density[model::phase_untagged] = s.specimen.density[model::phase_mortar];
    mortar_t.require("density", s.specimen.density[1] > 0, "must be > 0 kg/m^3");
    mortar_t.finish();
    Table aggregate_t = materials.table("aggregate");
    out.has_aggregate_material = aggregate_t.present();
    aggregate = mortar;
    if (aggregate_t.present()) {
        read_material(aggregate_t, aggregate, true);
        s.specimen.density[model::phase_aggregate] =
            aggregate_t.required_number("density", "kg/m^3");
        aggregate_t.require("density", s.specimen.density[2] > 0, "must be > 0 kg/m^3");
        aggregate_t.finish();
    } else {
        s.specimen.density[model::phase_aggregate] = s.specimen.density[model::phase_mortar];
    }
    materials.finish();

    Table itz = top.table("interface");
    model::InterfaceOverrides o;
    if (auto x = itz.number("degradation_factor")) {
        itz.require("degradation_factor", *x > 0, "must be > 0");
        o.degradation_factor = *x;
    }
    {
        auto opt = [&](const std::string& key, std::optional<double>& v, bool angle) {
            if (auto x = itz.number(key))
                v = angle ? degrees(*x) : *x;
        };
        opt("micro_young_modulus", o.micro_young_modulus, false);
        opt("shear_normal_stiffness_ratio", o.shear_normal_stiffness_ratio, false);
        opt("compaction_stiffness_ratio", o.compaction_stiffness_ratio, false);
        opt("consolidation_stiffness_ratio", o.consolidation_stiffness_ratio, false);
        opt("compaction_onset_strain", o.compaction_onset_strain, false);
        opt("consolidation_strain", o.consolidation_strain, false);
        opt("tensile_strength", o.tensile_strength, false);
        opt("softening", o.softening, false);
        opt("cohesion", o.cohesion, false);
        opt("residual_cohesion", o.residual_cohesion, false);
        opt("link_friction_angle", o.link_friction_angle, true);
        opt("contact_friction_angle", o.contact_friction_angle, true);
    }
    itz.finish();
    s.parameters.pair[model::mortar_mortar] = mortar;
    s.parameters.pair[model::aggregate_aggregate] = aggregate;
    s.parameters.pair[model::interface] = model::interface_material(mortar, aggregate, o);
    s.parameters.density = s.specimen.density;
    const auto where = [&](const char* table, int line) {
        return fmt::format("{}:{}: [{}]", file, line, table);
    };
    model::validate(mortar, where("materials.mortar", mortar_t.line()),
                    s.parameters.cohesion_reading);
    if (aggregate_t.present())
        model::validate(aggregate, where("materials.aggregate", aggregate_t.line()),
                        s.parameters.cohesion_reading);
    model::validate(s.parameters.pair[model::interface],
                    itz.present()
                        ? where("interface", itz.line())
                        : fmt::format("{}: interface (mixed from mortar and aggregate)", file),
                    s.parameters.cohesion_reading);

    Table load = top.table("loading");
    auto& l = s.loading;
    const auto type =
        load.choice("type", {"uniaxial_compression", "uniaxial_tension", "hydrostatic", "triaxial"},
                    std::nullopt);
    l.type = type == "uniaxial_compression" ? loading::LoadingType::uniaxial_compression
             : type == "uniaxial_tension"   ? loading::LoadingType::uniaxial_tension
             : type == "hydrostatic"        ? loading::LoadingType::hydrostatic
                                            : loading::LoadingType::triaxial;
    const bool axial = l.type != loading::LoadingType::hydrostatic;
    const bool pressure =
        l.type == loading::LoadingType::hydrostatic || l.type == loading::LoadingType::triaxial;
    if (l.type == loading::LoadingType::uniaxial_compression)
        l.platens = load.choice("platens", {"walls", "clamped"}, "walls") == "clamped"
                        ? loading::Platens::clamped
                        : loading::Platens::walls;
    if (l.type == loading::LoadingType::uniaxial_compression ||
        l.type == loading::LoadingType::uniaxial_tension) {
        if (auto h = load.number_or_auto("clamped_layer_thickness", std::nullopt)) {
            load.require("clamped_layer_thickness", *h > 0, "must be > 0 m or \"auto\"");
            l.clamped_layer_thickness = *h;
        }
    }
    if (axial) {
        l.axial_strain_rate = load.required_number("axial_strain_rate", "1/s");
        load.require("axial_strain_rate", l.axial_strain_rate > 0, "must be > 0 (1/s)");
    }
    if (pressure) {
        l.confining_pressure = load.required_number(
            "confining_pressure",
            l.type == loading::LoadingType::triaxial ? "Pa" : "target pressure, Pa");
        load.require("confining_pressure", l.confining_pressure > 0, "must be > 0 Pa");
        l.pressure_rate = load.required_number("pressure_rate", "Pa/s");
        load.require("pressure_rate", l.pressure_rate > 0, "must be > 0 Pa/s");
        if (auto x = load.number("hold_tolerance")) {
            load.require("hold_tolerance", *x > 0 && *x < 1, "must lie in (0, 1)");
            l.hold_tolerance = *x;
        }
    }
    load.finish();

    Table stop = top.table("stop");
    if (axial) {
        l.stop_axial_strain = stop.required_number("axial_strain", "axial strain magnitude");
        stop.require("axial_strain", l.stop_axial_strain > 0 && l.stop_axial_strain < 0.5,
                     "must lie in (0, 0.5)");
        if (auto f = stop.number("post_peak_stress_fraction")) {
            stop.require("post_peak_stress_fraction", *f > 0 && *f < 1, "must lie in (0, 1)");
            l.stop_post_peak_fraction = f;
        }
        l.post_peak_min_strain = 0.1 * l.stop_axial_strain;
        if (auto x = stop.number_or_auto("post_peak_min_strain", std::nullopt)) {
            stop.require("post_peak_min_strain", *x >= 0, "must be >= 0");
            l.post_peak_min_strain = *x;
        }
    }
    if (auto n = stop.number("max_steps")) {
        stop.require("max_steps", *n >= 0 && std::floor(*n) == *n, "must be a whole number >= 0");
        l.max_steps = static_cast<std::int64_t>(*n);
    }
    if (pressure)
        if (auto x = stop.number("max_hold_fraction")) {
            stop.require("max_hold_fraction", *x > 0, "must be > 0");
            l.max_hold_fraction = *x;
        }
    stop.finish();

    Table num = top.table("numerics");
    auto& n = s.numerics;
    if (auto x = num.number("damping")) {
        num.require("damping", *x >= 0 && *x < 1, "must lie in [0, 1)");
        n.damping = *x;
    }
    if (auto x = num.number("time_step_safety")) {
        num.require("time_step_safety", *x > 0 && *x <= 1, "must lie in (0, 1]");
        n.time_step_safety = *x;
    }
    if (auto x = num.number_or_auto("time_step", std::nullopt)) {
        num.require("time_step", *x > 0, "must be > 0 s or \"auto\"");
        n.forced_time_step = x;
    }
    if (auto x = num.number("time_step_update_interval")) {
        num.require("time_step_update_interval", *x >= 1 && std::floor(*x) == *x,
                    "must be a whole number >= 1");
        n.time_step_interval = static_cast<int>(*x);
    }
    if (auto x = num.number("verlet_skin")) {
        num.require("verlet_skin", *x > 0, "must be > 0 (mean radii)");
        n.verlet_skin = *x;
    }
    if (auto x = num.number_or_auto("wall_stiffness_factor", std::nullopt)) {
        num.require("wall_stiffness_factor", *x > 0, "must be > 0 or \"auto\"");
        s.specimen.wall_stiffness_factor = x;
    }
    if (auto x = num.number("servo_transits")) {
        num.require("servo_transits", *x >= 1, "must be >= 1");
        l.servo_transits = *x;
    }
    if (auto x = num.number("threads")) {
        num.require("threads", *x >= 0 && std::floor(*x) == *x, "must be a whole number >= 0");
        n.threads = static_cast<int>(*x);
    }
    num.finish();

    Table output = top.table("output");
    if (auto x = output.number("history_interval")) {
        output.require("history_interval", *x >= 1 && std::floor(*x) == *x,
                       "must be a whole number of steps >= 1");
        s.output.history_interval = static_cast<std::int64_t>(*x);
    }
    s.output.snapshot_strains = output.numbers("snapshot_strains");
    for (double e : s.output.snapshot_strains)
        output.require("snapshot_strains", e >= 0, "must be strain magnitudes >= 0");
    if (auto b = output.boolean("snapshot_at_end"))
        s.output.snapshot_at_end = *b;
    output.finish();

    top.finish();
    return out;
}

SceneFile read_scene(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read scene file '" + path.string() + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_scene(ss.str(), path.string(), path.parent_path());
}

} // namespace tomodem::dem::io
