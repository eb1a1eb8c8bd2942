// Namelist deck -> case JSON (architecture.md §6). Presets of manual Section IX for
// everything the deck does not give, English -> SI with the exact factors of
// core/units.hpp, the schema's layout (configs/schema/case-format.md), blocks at their
// presets omitted, then ragmop::validate_case with each problem traced back to the
// namelist variable it came from. See ragmop/io/namelist.hpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ragmop/core/units.hpp"
#include "ragmop/evaluation/functions.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/io/namelist.hpp"
#include "ragmop/io/text_file.hpp"
#include "ragmop/optimizer/kdb.hpp"

namespace ragmop::namelist {

namespace {

using ojson = nlohmann::ordered_json;

// Table 9-1 units -> SI of optimization.terminal: code 15 is lb/ft^2, code 20 n mi; the
// others are already SI (payload in kg, angles in deg).
double function_to_si(int code) {
    if (code == 15) return units::lbf_per_ft2;
    if (code == 20) return units::nmi;
    return 1.0;
}

// Table 9-1 names: evaluation/functions (function_name); Table 9-2 names: optimizer/kdb
// through io/case_json (kdb_parameter_name). One table each.

// `text` with every byte outside printable ASCII as '?' (JSON strings must be UTF-8).
std::string printable(std::string text) {
    for (char& c : text)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    return text;
}

// Converted values keep 12 significant digits: the deck's reals carry at most 9 (Univac
// single precision) or 18 (double), and this drops binary noise such as 37421.370525000004.
double round12(double x) {
    if (x == 0.0 || !std::isfinite(x)) return x;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    return std::strtod(buf, nullptr);
}

struct Prov {
    std::string label;  // "TAUT(3)", "PNM(.,1)", "WO1 (preset)"
    SourcePos pos;
};

class Builder {
public:
    Builder(std::map<std::string, Variable>& state, std::vector<Diagnostic>& diags, const ImportOptions& opt, int case_no)
        : st_(state), diags_(diags), opt_(opt), case_no_(case_no) {}

    ojson build();
    const std::map<std::string, Prov>& provenance() const { return prov_; }

private:
    const Variable& V(const char* name) const { return st_.at(name); }

    static std::string elem_label(const Variable& v, int i, int j = 1) {
        std::string s(v.spec->name);
        if (v.spec->dim2 > 1) return s + "(" + std::to_string(i) + "," + std::to_string(j) + ")";
        if (v.spec->dim1 > 1) return s + "(" + std::to_string(i) + ")";
        return s;
    }

    // Value in SI (the JSON's unit).
    static double si(const Variable& v, int i, int j = 1) {
        const double x = v.at(i, j);
        return v.spec->to_si == 1.0 ? x : round12(x * v.spec->to_si);
    }

    void note(const std::string& ptr, const Variable& v, int i, int j = 1) {
        Prov p{elem_label(v, i, j), v.pos(i, j)};
        if (!v.is_given(i, j)) p.label += " (preset)";
        prov_[ptr] = p;
    }
    void note_all(const std::string& ptr, const Variable& v, int j, int n, const std::string& which) {
        SourcePos first{};
        for (int i = 1; i <= n; ++i)
            if (v.is_given(i, j)) { first = v.pos(i, j); break; }
        if (first.line == 0) first = v.first;
        prov_[ptr] = {std::string(v.spec->name) + which, first};
        for (int i = 1; i <= n; ++i) note(ptr + "/" + std::to_string(i - 1), v, i, j);
    }

    void error(SourcePos p, std::string m) { diags_.push_back({p, std::move(m), false}); }
    void warn(SourcePos p, std::string m) { diags_.push_back({p, std::move(m), true}); }

    // Integer-valued input (flags, counts), for REAL variables like TNE too.
    std::optional<long> integral(const Variable& v, int i, int j = 1) {
        const double x = v.at(i, j);
        if (x != std::floor(x) || std::fabs(x) > 1e9) {
            error(v.pos(i, j), elem_label(v, i, j) + " must be a whole number (got " + fmt(x) + ")");
            return std::nullopt;
        }
        return static_cast<long>(x);
    }

    static std::string fmt(double x) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.9g", x);
        return buf;
    }

    // Length of the strictly increasing leading entries of column j (at least 1): how
    // RAGMOP-style tables without a count variable are sized (PNM, ALTBAS, TBDWT, SRMTTB).
    static int increasing_prefix(const Variable& v, int j = 1) {
        int n = 1;
        while (n < v.spec->dim1 && v.at(n + 1, j) > v.at(n, j)) ++n;
        return n;
    }

    // Warns once per variable about entries of column j beyond n that differ from the preset.
    void warn_beyond(const Variable& v, int j, int n, const std::string& why) {
        for (int i = n + 1; i <= v.spec->dim1; ++i)
            if (v.is_given(i, j) && v.at(i, j) != element_preset(*v.spec, (i - 1) + (j - 1) * v.spec->dim1)) {
                warn(v.pos(i, j), elem_label(v, i, j) + " = " + fmt(v.at(i, j)) + " ignored: " + why);
                return;
            }
    }

    bool column_nonzero(const Variable& v, int j, int n) const {
        for (int i = 1; i <= n; ++i)
            if (v.at(i, j) != 0.0) return true;
        return false;
    }

    // Scalar written when it differs from its preset.
    template <class Obj>
    void put_if_changed(Obj& o, const std::string& base, const char* key, const char* var) {
        const Variable& v = V(var);
        if (v.at(1) == v.spec->preset) return;
        o[key] = si(v, 1);
        note(base + "/" + key, v, 1);
    }

    ojson build_stage(int s, int n_stages);
    void build_stage_aero(ojson& st, int j, const std::string& base);
    void build_stage_reference(ojson& st, int j, const std::string& base);
    void build_stage_base_force(ojson& st, int j, const std::string& base);
    void build_stage_cg(ojson& st, int j, const std::string& base);
    void build_stage_engines(ojson& st, int j, const std::string& base);
    void build_stage_attitude(ojson& st, int s, int j, const std::string& base);
    ojson build_events(int n_events, const std::vector<int>& stage_of);
    void build_optimization(ojson& doc, int n_events);
    void warn_ignored();
    void build_identity(ojson& doc);
    void build_earth(ojson& doc);
    void build_launch(ojson& doc);
    void build_wind(ojson& doc);
    bool read_structure(int& n_stages, int& n_events, std::vector<int>& stage_of);
    void build_stages(ojson& doc, int n_stages);
    void build_srm(ojson& doc, int n_events);
    void build_parallel_burn(ojson& doc);
    void build_control(ojson& doc, int n_stages);
    void check_jump();
    void build_payload(ojson& doc);
    void build_flyback(ojson& doc);
    void build_integrator(ojson& doc);

    std::map<std::string, Variable>& st_;
    std::vector<Diagnostic>& diags_;
    const ImportOptions& opt_;
    int case_no_;
    std::map<std::string, Prov> prov_;
};

void Builder::build_stage_aero(ojson& st, int j, const std::string& base) {
    // Aerodynamics against PNM(.,j); absent when every coefficient is zero (vacuum stage).
    const Variable& pnm = V("PNM");
    const int nm = increasing_prefix(pnm, j);
    struct Col { const char* var; const char* key; };
    const Col cols[] = {{"CAO", "ca0"},           {"CAALP", "ca_alpha_per_deg"}, {"CNO", "cn0"},
                        {"CNALP", "cn_alpha_per_deg"}, {"CYBETA", "cy_beta_per_deg"}, {"CMO", "cm0"},
                        {"CMALP", "cm_alpha_per_deg"}, {"CLBETA", "cl_beta_per_deg"}, {"CNBETA", "cn_beta_per_deg"},
                        {"TALFP", "alpha_schedule_deg"}};
    bool any_aero = false;
    for (const auto& c : cols) any_aero = any_aero || column_nonzero(V(c.var), j, nm);
    const std::string why_mach = "beyond the strictly increasing Mach numbers PNM(1.." + std::to_string(nm) + "," +
                                 std::to_string(j) + ")";
    warn_beyond(pnm, j, nm, "not increasing: the Mach table ends at PNM(" + std::to_string(nm) + "," + std::to_string(j) + ")");
    for (const auto& c : cols) warn_beyond(V(c.var), j, nm, why_mach);
    if (any_aero) {
        ojson aero = ojson::object();
        ojson mach = ojson::array();
        for (int i = 1; i <= nm; ++i) mach.push_back(pnm.at(i, j));
        aero["mach"] = mach;
        note_all(base + "/aero/mach", pnm, j, nm, "(.," + std::to_string(j) + ")");
        for (const auto& c : cols) {
            const Variable& v = V(c.var);
            if (!column_nonzero(v, j, nm)) continue;
            ojson a = ojson::array();
            for (int i = 1; i <= nm; ++i) a.push_back(si(v, i, j));
            aero[c.key] = a;
            note_all(base + "/aero/" + c.key, v, j, nm, "(.," + std::to_string(j) + ")");
        }
        st["aero"] = aero;
    }
}

void Builder::build_stage_reference(ojson& st, int j, const std::string& base) {
    const Variable& xlen = V("XLEN");
    if (xlen.at(j) != 0.0) {
        st["reference_length_m"] = xlen.at(j);
        note(base + "/reference_length_m", xlen, j);
    }
    const Variable& xref = V("XREF");
    const Variable& zref = V("ZREF");
    if (xref.at(j) != 0.0 || zref.at(j) != 0.0) {
        st["aero_reference_point_m"] = {{"x", xref.at(j)}, {"z", zref.at(j)}};
        note(base + "/aero_reference_point_m/x", xref, j);
        note(base + "/aero_reference_point_m/z", zref, j);
        prov_[base + "/aero_reference_point_m"] = {"XREF/ZREF(" + std::to_string(j) + ")", xref.pos(j)};
    }
}

void Builder::build_stage_base_force(ojson& st, int j, const std::string& base) {
    // Base force against ALTBAS(.,j).
    const Variable& altbas = V("ALTBAS");
    const Variable& baxial = V("BAXIAL");
    const int nb = increasing_prefix(altbas, j);
    warn_beyond(altbas, j, nb, "not increasing: the base-force table ends at ALTBAS(" + std::to_string(nb) + "," + std::to_string(j) + ")");
    warn_beyond(baxial, j, nb, "beyond the strictly increasing altitudes ALTBAS(1.." + std::to_string(nb) + "," + std::to_string(j) + ")");
    if (column_nonzero(baxial, j, nb)) {
        ojson alt = ojson::array(), f = ojson::array();
        for (int i = 1; i <= nb; ++i) {
            alt.push_back(altbas.at(i, j));
            f.push_back(si(baxial, i, j));
        }
        st["base_force"] = {{"altitude_m", alt}, {"force_N", f}};
        note_all(base + "/base_force/altitude_m", altbas, j, nb, "(.," + std::to_string(j) + ")");
        note_all(base + "/base_force/force_N", baxial, j, nb, "(.," + std::to_string(j) + ")");
    }
}

void Builder::build_stage_cg(ojson& st, int j, const std::string& base) {
    // Centre of gravity against TBDWT(.,j).
    const Variable& tbdwt = V("TBDWT");
    const Variable& txcg = V("TXCG");
    const Variable& tzcg = V("TZCG");
    const int nc = increasing_prefix(tbdwt, j);
    warn_beyond(tbdwt, j, nc, "not increasing: the c.g. table ends at TBDWT(" + std::to_string(nc) + "," + std::to_string(j) + ")");
    for (const Variable* v : {&txcg, &tzcg})
        warn_beyond(*v, j, nc, "beyond the strictly increasing TBDWT(1.." + std::to_string(nc) + "," + std::to_string(j) + ")");
    if (column_nonzero(txcg, j, nc) || column_nonzero(tzcg, j, nc)) {
        ojson dm = ojson::array(), x = ojson::array(), z = ojson::array();
        for (int i = 1; i <= nc; ++i) {
            dm.push_back(si(tbdwt, i, j));
            x.push_back(txcg.at(i, j));
            z.push_back(tzcg.at(i, j));
        }
        st["cg"] = {{"delta_mass_kg", dm}, {"x_m", x}, {"z_m", z}};
        note_all(base + "/cg/delta_mass_kg", tbdwt, j, nc, "(.," + std::to_string(j) + ")");
        note_all(base + "/cg/x_m", txcg, j, nc, "(.," + std::to_string(j) + ")");
        note_all(base + "/cg/z_m", tzcg, j, nc, "(.," + std::to_string(j) + ")");
    }
}

void Builder::build_stage_engines(ojson& st, int j, const std::string& base) {
    // Liquid-engine thrust points: up to the last non-zero point of the column.
    const Variable& xgp = V("XGP");
    const Variable& ygp = V("YGP");
    const Variable& zgp = V("ZGP");
    int ne = 0;
    for (int i = 1; i <= xgp.spec->dim1; ++i)
        if (xgp.at(i, j) != 0.0 || ygp.at(i, j) != 0.0 || zgp.at(i, j) != 0.0) ne = i;
    if (ne > 0) {
        ojson eng = ojson::array();
        for (int i = 1; i <= ne; ++i) {
            eng.push_back({{"x_m", xgp.at(i, j)}, {"y_m", ygp.at(i, j)}, {"z_m", zgp.at(i, j)}});
            prov_[base + "/engines/" + std::to_string(i - 1)] = {"XGP/YGP/ZGP(" + std::to_string(i) + "," + std::to_string(j) + ")", xgp.pos(i, j)};
        }
        st["engines"] = eng;
    }
    prov_[base + "/engines"] = {"XGP/YGP/ZGP(.," + std::to_string(j) + ")", xgp.first};
}

void Builder::build_stage_attitude(ojson& st, int s, int j, const std::string& base) {
    // Attitude polynomials: order + 1 fitting points. Stage 1 uses TTBL/CPTBL/CYTBL,
    // stage 2 TOBL/CPOTBL/CYOTBL; yaw times are TTBL(11..) / TOBL(11..) (§9.2).
    const Variable& times = V(s == 0 ? "TTBL" : "TOBL");
    const Variable& pitch = V(s == 0 ? "CPTBL" : "CPOTBL");
    const Variable& yaw = V(s == 0 ? "CYTBL" : "CYOTBL");
    const Variable& kp = V("KP");
    const Variable& ky = V("KY");
    auto polynomial = [&](const char* key, const Variable& order_var, const Variable& angles, int time_offset) {
        const auto order = integral(order_var, j);
        if (!order) return;
        if (*order < 0 || *order > 9) {
            error(order_var.pos(j), elem_label(order_var, j) + " must be 0..4 (got " + std::to_string(*order) + ")");
            return;
        }
        const int n = static_cast<int>(*order) + 1;
        bool nonzero = *order != 0;
        for (int i = 1; i <= n; ++i) nonzero = nonzero || times.at(time_offset + i) != 0.0 || angles.at(i) != 0.0;
        for (int i = n + 1; i <= 10; ++i) {
            for (const auto* v : {&angles, &times}) {
                const int idx = v == &times ? time_offset + i : i;
                if (v->is_given(idx) && v->at(idx) != 0.0) {
                    warn(v->pos(idx), elem_label(*v, idx) + " = " + fmt(v->at(idx)) + " ignored: " +
                                          elem_label(order_var, j) + " = " + std::to_string(*order) + " uses " +
                                          std::to_string(n) + " point" + (n == 1 ? "" : "s"));
                    i = 11;
                    break;
                }
            }
        }
        const std::string p = base + "/" + key;
        prov_[p] = {std::string(angles.spec->name) + "/" + std::string(times.spec->name), angles.first};
        if (!nonzero) return;  // order 0 through (0 s, 0 deg): the preset
        ojson t = ojson::array(), a = ojson::array();
        for (int i = 1; i <= n; ++i) {
            t.push_back(times.at(time_offset + i));
            a.push_back(angles.at(i));
            note(p + "/time_s/" + std::to_string(i - 1), times, time_offset + i);
            note(p + "/angle_deg/" + std::to_string(i - 1), angles, i);
        }
        st[key] = {{"order", *order}, {"time_s", t}, {"angle_deg", a}};
        note(p + "/order", order_var, j);
        prov_[p + "/time_s"] = {std::string(times.spec->name) + "(" + std::to_string(time_offset + 1) + ".." +
                                    std::to_string(time_offset + n) + ")", times.pos(time_offset + 1)};
        prov_[p + "/angle_deg"] = {std::string(angles.spec->name) + "(1.." + std::to_string(n) + ")", angles.pos(1)};
    };
    polynomial("pitch", kp, pitch, 0);
    polynomial("yaw", ky, yaw, 10);
}

ojson Builder::build_stage(int s, int n_stages) {
    const int j = s + 1;
    const std::string base = "/stages/" + std::to_string(s);
    ojson st = ojson::object();

    build_stage_aero(st, j, base);
    build_stage_reference(st, j, base);
    build_stage_base_force(st, j, base);
    build_stage_cg(st, j, base);
    build_stage_engines(st, j, base);
    build_stage_attitude(st, s, j, base);
    (void)n_stages;
    return st;
}

ojson Builder::build_events(int n_events, const std::vector<int>& stage_of) {
    ojson evs = ojson::array();
    const Variable& taut = V("TAUT");
    const Variable& tne = V("TNE");
    const Variable& jthr = V("JTHR");
    const Variable& mswch = V("MSWCH");
    const Variable& glim = V("GLIM");
    const Variable& noevnt = V("NOEVNT");
    for (int i = 1; i <= n_events; ++i) {
        const std::string p = "/thrust_events/" + std::to_string(i - 1);
        ojson e = ojson::object();
        e["stage"] = stage_of[static_cast<std::size_t>(i - 1)];
        prov_[p + "/stage"] = {"NOEVNT", noevnt.first};
        e["duration_s"] = taut.at(i);
        note(p + "/duration_s", taut, i);
        const auto liquid = integral(tne, 1, i);
        const auto motors = integral(tne, 2, i);
        e["liquid_engines"] = liquid.value_or(0);
        note(p + "/liquid_engines", tne, 1, i);
        e["srm_engines"] = motors.value_or(0);
        note(p + "/srm_engines", tne, 2, i);
        const auto use_srm = integral(jthr, i);
        if (use_srm && *use_srm != 0 && *use_srm != 1)
            error(jthr.pos(i), elem_label(jthr, i) + " must be 0 or 1 (got " + std::to_string(*use_srm) + ")");
        e["use_srm"] = use_srm.value_or(0) == 1;
        note(p + "/use_srm", jthr, i);

        struct Key { const char* var; const char* key; };
        for (const Key k : {Key{"FLBS", "thrust_vac_per_engine_N"}, Key{"AE", "exit_area_per_engine_m2"},
                            Key{"WDOT", "mass_flow_per_engine_kg_s"}, Key{"CISP", "throttle_isp_s"},
                            Key{"FUELIQ", "fuel_kg"}}) {
            const Variable& v = V(k.var);
            note(p + "/" + k.key, v, i);
            if (v.at(i) != 0.0) e[k.key] = si(v, i);
        }

        // MSWCH (Table 9-3): |MSWCH| 0-3 time, 4-7 fuel; 1,3,5,7 g-limit; 2,3,6,7 VSUBR;
        // the sign selects continuous (+) or discrete (-) throttling at the g-limit.
        const auto m = integral(mswch, i);
        const long am = m ? std::labs(*m) : 4;
        if (am > 7) error(mswch.pos(i), elem_label(mswch, i) + " must be -7..7 (Table 9-3; got " + std::to_string(*m) + ")");
        e["end_on"] = am >= 4 ? "fuel" : "time";
        note(p + "/end_on", mswch, i);
        const bool g_on = am % 2 == 1;
        if (g_on) {
            e["g_limit"] = {{"value_g", glim.at(i)}, {"mode", m.value_or(4) < 0 ? "discrete" : "continuous"}};
            note(p + "/g_limit/value_g", glim, i);
            note(p + "/g_limit/mode", mswch, i);
            note(p + "/g_limit", mswch, i);
        } else if (glim.at(i) != glim.spec->preset) {
            warn(glim.pos(i), elem_label(glim, i) + " = " + fmt(glim.at(i)) + " ignored: " + elem_label(mswch, i) +
                                  " = " + std::to_string(m.value_or(4)) + " turns no g-limit trigger on (Table 9-3)");
        }
        if (am == 2 || am == 3 || am == 6 || am == 7) {
            e["relative_velocity_cutoff"] = true;
            note(p + "/relative_velocity_cutoff", mswch, i);
        }

        const Variable& wtjet = V("WTJET");
        note(p + "/jettison_mass_kg", wtjet, i);
        if (wtjet.at(i) != 0.0) e["jettison_mass_kg"] = si(wtjet, i);
        const Variable& print = V("PRINT");
        note(p + "/print_interval_s", print, i);
        if (print.at(i) != 10.0) e["print_interval_s"] = print.at(i);
        const Variable& step = V("STEP");
        note(p + "/step_s", step, i);
        if (step.at(i) != element_preset(*step.spec, i - 1)) e["step_s"] = step.at(i);
        const Variable& s = V("S");
        note(p + "/reference_area_m2", s, i);
        if (s.at(i) != 0.0) e["reference_area_m2"] = s.at(i);
        const Variable& ncord = V("NCORD");
        note(p + "/coordinated_turn", ncord, i);
        if (const auto nc = integral(ncord, i); nc && *nc != 0) e["coordinated_turn"] = *nc;
        evs.push_back(e);
    }

    // Per-event data beyond the last event (NOEVNT) is dead input.
    for (const char* name : {"TAUT", "FLBS", "AE", "WDOT", "CISP", "FUELIQ", "JTHR", "MSWCH", "GLIM", "WTJET",
                             "PRINT", "STEP", "S", "NCORD"}) {
        const Variable& v = V(name);
        for (int i = n_events + 1; i <= v.spec->dim1; ++i)
            if (v.is_given(i) && v.at(i) != element_preset(*v.spec, i - 1)) {
                warn(v.pos(i), elem_label(v, i) + " = " + fmt(v.at(i)) + " ignored: NOEVNT defines " +
                                   std::to_string(n_events) + " thrust event" + (n_events == 1 ? "" : "s"));
                break;
            }
    }
    for (int i = 1; i <= 15; ++i)
        for (int r = 1; r <= 4; ++r) {
            const bool beyond = i > n_events && r <= 2;
            if ((r >= 3 || beyond) && tne.is_given(r, i) && tne.at(r, i) != 0.0) {
                warn(tne.pos(r, i), elem_label(tne, r, i) + " = " + fmt(tne.at(r, i)) + " ignored: " +
                                        (r >= 3 ? "TNE(3..4,i) are computed by the program (§9.2)"
                                                : "NOEVNT defines " + std::to_string(n_events) + " thrust events"));
                i = 16;
                break;
            }
        }
    return evs;
}

void Builder::build_optimization(ojson& doc, int n_events) {
    const Variable& kdb = V("KDB");
    const Variable& kdt = V("KDT");
    ojson params = ojson::array();
    std::vector<int> chosen;
    for (int k = 1; k <= kdb.spec->dim1; ++k) {
        const auto f = integral(kdb, k);
        if (!f || *f == 0) continue;
        if (*f != 1) {
            error(kdb.pos(k), elem_label(kdb, k) + " must be 0 or 1 (got " + std::to_string(*f) + ")");
            continue;
        }
        // A deck's KDB is Table 9-2's: locations 24-30 are unused there (not TAUT(11..15)).
        const std::string name = k <= kLastTable92Code ? kdb_parameter_name(k) : std::string();
        if (name.empty()) {
            warn(kdb.pos(k), elem_label(kdb, k) + " = 1 ignored: Table 9-2 defines KDB locations 1-23 only");
            continue;
        }
        note("/optimization/parameters/" + std::to_string(params.size()), kdb, k);
        params.push_back(name);
        chosen.push_back(k);
    }
    prov_["/optimization/parameters"] = {"KDB", kdb.first};
    for (int k = 1; k <= kdt.spec->dim1; ++k)
        if (kdt.at(k) != 0.0 && std::find(chosen.begin(), chosen.end(), k) == chosen.end()) {
            warn(kdt.pos(k), elem_label(kdt, k) + " = " + fmt(kdt.at(k)) + " ignored: KDB(" + std::to_string(k) +
                                 ") does not optimise TAUT(" + std::to_string(k) + ")");
            break;
        }

    if (params.empty()) {
        for (const char* name : {"KCDPHI", "KCDRES", "PSIREQ", "PSIRST", "END", "NVRST", "NMAX", "LPRINT", "SPRADB",
                                 "SPRADO", "SYRADB", "SYRADO"}) {
            const Variable& v = V(name);
            for (int i = 1; i <= v.spec->dim1; ++i)
                if (v.is_given(i) && v.at(i) != element_preset(*v.spec, i - 1)) {
                    warn(v.first, std::string(name) +
                                      " ignored: KDB selects no parameter, so no optimization block is written (the case can only be simulated)");
                    i = v.spec->dim1;
                    name = nullptr;
                    break;
                }
            if (!name) break;
        }
        return;
    }

    ojson opt = ojson::object();
    opt["parameters"] = params;
    ojson tank = ojson::object();
    for (int k : chosen) {
        if (k > 10 || kdt.at(k) == 0.0) continue;
        const auto d = integral(kdt, k);
        if (!d) continue;
        tank[kdb_parameter_name(k)] = k + *d;  // the namelist counts from event k (§9.2 example)
        note("/optimization/tank_limit_events/" + kdb_parameter_name(k), kdt, k);
    }
    if (!tank.empty()) opt["tank_limit_events"] = tank;
    prov_["/optimization/tank_limit_events"] = {"KDT", kdt.first};

    const Variable& kcdphi = V("KCDPHI");
    const Variable& psireq = V("PSIREQ");
    const Variable& end = V("END");
    const Variable& kcdres = V("KCDRES");
    const Variable& psirst = V("PSIRST");
    auto function = [&](ojson& o, const Variable& v, int i) -> int {
        const auto c = integral(v, i);
        const int code = static_cast<int>(c.value_or(0));
        if (const std::string n = ragmop::function_name(code); !n.empty()) o["name"] = n;
        else o["code"] = code;
        return code;
    };
    ojson payoff = ojson::object();
    const int payoff_code = function(payoff, kcdphi, 1);
    if (payoff_code == 0) error(kcdphi.pos(1), "KCDPHI(1) must give the payoff code (Table 9-1)");
    opt["payoff"] = payoff;
    note("/optimization/payoff", kcdphi, 1);
    note("/optimization/payoff/name", kcdphi, 1);
    note("/optimization/payoff/code", kcdphi, 1);

    ojson terminal = ojson::array();
    int n_term = 0;
    for (int k = 2; k <= kcdphi.spec->dim1 && kcdphi.at(k) != 0.0; ++k) {
        ojson c = ojson::object();
        const int code = function(c, kcdphi, k);
        const double f = function_to_si(code);
        c["target"] = f == 1.0 ? psireq.at(k - 1) : round12(psireq.at(k - 1) * f);
        c["tolerance"] = f == 1.0 ? end.at(k - 1) : round12(end.at(k - 1) * f);
        const std::string p = "/optimization/terminal/" + std::to_string(n_term);
        note(p, kcdphi, k);
        note(p + "/name", kcdphi, k);
        note(p + "/code", kcdphi, k);
        note(p + "/target", psireq, k - 1);
        note(p + "/tolerance", end, k - 1);
        terminal.push_back(c);
        ++n_term;
    }
    if (!terminal.empty()) opt["terminal"] = terminal;
    ojson inter = ojson::array();
    for (int k = 1; k <= kcdres.spec->dim1 && kcdres.at(k) != 0.0; ++k) {
        ojson c = ojson::object();
        const int code = function(c, kcdres, k);
        const double f = function_to_si(code);
        c["target"] = f == 1.0 ? psirst.at(k) : round12(psirst.at(k) * f);
        const int e = n_term + k;  // END(I): KCDPHI(I+1) first, then KCDRES(I-N) (§9.2)
        if (e > end.spec->dim1) {
            error(kcdres.pos(k), "KCDRES(" + std::to_string(k) + ") has no tolerance: END(" + std::to_string(e) +
                                     ") is beyond END's dimension (10)");
            c["tolerance"] = 0.0;
        } else {
            c["tolerance"] = f == 1.0 ? end.at(e) : round12(end.at(e) * f);
        }
        const std::string p = "/optimization/intermediate/" + std::to_string(k - 1);
        note(p, kcdres, k);
        note(p + "/name", kcdres, k);
        note(p + "/code", kcdres, k);
        note(p + "/target", psirst, k);
        if (e <= end.spec->dim1) note(p + "/tolerance", end, e);
        inter.push_back(c);
    }
    if (!inter.empty()) opt["intermediate"] = inter;

    const Variable& nvrst = V("NVRST");
    if (const auto nv = integral(nvrst, 1); nv && *nv != 0) {
        opt["intermediate_event"] = *nv;
        note("/optimization/intermediate_event", nvrst, 1);
        if (*nv > n_events) warn(nvrst.pos(1), "NVRST = " + std::to_string(*nv) + " is beyond the last thrust event");
    }
    // NMAX: always written, the manual's preset 0 (nominal only) differs from the
    // schema's default 30.
    const Variable& nmax = V("NMAX");
    opt["max_iterations"] = integral(nmax, 1).value_or(0);
    note("/optimization/max_iterations", nmax, 1);
    if (!nmax.any_given())
        warn(kdb.first, "NMAX not given: the manual's preset NMAX = 0 is imported (max_iterations 0: the nominal is flown, "
                        "nothing is optimised); give NMAX to optimise");
    const Variable& lprint = V("LPRINT");
    if (lprint.at(1) != 0.0) {
        opt["print_level"] = integral(lprint, 1).value_or(0);
        note("/optimization/print_level", lprint, 1);
    }
    ojson pert = ojson::object();
    put_if_changed(pert, "/optimization/perturbations", "booster_pitch_deg", "SPRADB");
    put_if_changed(pert, "/optimization/perturbations", "booster_yaw_deg", "SYRADB");
    put_if_changed(pert, "/optimization/perturbations", "orbiter_pitch_deg", "SPRADO");
    put_if_changed(pert, "/optimization/perturbations", "orbiter_yaw_deg", "SYRADO");
    if (!pert.empty()) opt["perturbations"] = pert;
    doc["optimization"] = opt;
}

void Builder::warn_ignored() {
    for (const auto& spec : variable_table()) {
        if (spec.ignored.empty()) continue;
        const Variable& v = st_.at(std::string(spec.name));
        for (int i = 0; i < spec.size(); ++i)
            if (v.given[static_cast<std::size_t>(i)] && v.values[static_cast<std::size_t>(i)] != element_preset(spec, i)) {
                warn(v.first, std::string(spec.name) + " ignored: " + std::string(spec.ignored));
                break;
            }
    }
}

void Builder::build_identity(ojson& doc) {
    // HEAD (the page identification field) names the case; else the deck's file name.
    const Variable& head = V("HEAD");
    std::string name;
    for (char c : head.text) {
        if (c == ' ' && (name.empty() || name.back() == ' ')) continue;
        name += c;
    }
    // A card holds printable ASCII only; any other byte (not UTF-8 text in the case JSON
    // either) is written as '?'.
    if (std::string clean = printable(name); clean != name) {
        warn(head.first, "HEAD holds bytes that are not printable ASCII (a card has none); each is written as '?'");
        name = std::move(clean);
    }
    while (!name.empty() && name.back() == ' ') name.pop_back();
    if (name.empty()) name = printable(std::filesystem::path(opt_.source).stem().string());
    if (name.empty()) name = "imported";
    doc["name"] = name;
    prov_["/name"] = {"HEAD", head.first};
    std::ostringstream desc;
    desc << "Imported by 'ragmop import' from " << printable(std::filesystem::path(opt_.source).filename().string())
         << ", $INPUT case " << case_no_;
    const Variable& cas = V("CASE");
    if (cas.is_given(1)) desc << " (CASE = " << fmt(cas.at(1)) << ")";
    desc << ".";
    doc["description"] = desc.str();
}

void Builder::build_earth(ojson& doc) {
    // Earth model constants (Table 9-9): written only when not at the presets.
    ojson earth = ojson::object();
    const Variable& jorb = V("JORB");
    if (const auto jo = integral(jorb, 1); jo && *jo != 0) {
        if (*jo != 1) error(jorb.pos(1), "JORB must be 0 (oblate) or 1 (spherical) (got " + std::to_string(*jo) + ")");
        earth["model"] = *jo == 1 ? "spherical" : "oblate";
        note("/earth/model", jorb, 1);
    }
    put_if_changed(earth, "/earth", "equatorial_radius_m", "RE");
    put_if_changed(earth, "/earth", "flattening", "FLAT");
    put_if_changed(earth, "/earth", "mu_m3_s2", "CMUE");
    put_if_changed(earth, "/earth", "cj", "CJ");
    put_if_changed(earth, "/earth", "h", "H");
    put_if_changed(earth, "/earth", "dj", "DJ");
    put_if_changed(earth, "/earth", "rotation_rate_rad_s", "OMEGA");
    put_if_changed(earth, "/earth", "g0_m_s2", "GZERO");
    if (!earth.empty()) doc["earth"] = earth;
}

void Builder::build_launch(ojson& doc) {
    // Launch: always written (a required block).
    ojson launch = ojson::object();
    launch["geodetic_latitude_deg"] = V("ALAT").at(1);
    note("/launch/geodetic_latitude_deg", V("ALAT"), 1);
    launch["longitude_deg"] = V("ALONG").at(1) == 0.0 ? 0.0 : -V("ALONG").at(1);  // ALONG is west positive
    note("/launch/longitude_deg", V("ALONG"), 1);
    launch["altitude_m"] = V("ALTLS").at(1);
    note("/launch/altitude_m", V("ALTLS"), 1);
    launch["azimuth_deg"] = V("AZ").at(1);
    note("/launch/azimuth_deg", V("AZ"), 1);
    launch["liftoff_mass_kg"] = si(V("WO1"), 1);
    note("/launch/liftoff_mass_kg", V("WO1"), 1);
    launch["time_s"] = V("TZERO").at(1);
    note("/launch/time_s", V("TZERO"), 1);
    doc["launch"] = launch;
}

void Builder::build_wind(ojson& doc) {
    // Wind: the first NWIND entries.
    const Variable& nwind = V("NWIND");
    const auto nw = integral(nwind, 1).value_or(0);
    if (nw < 0 || nw > 25) {
        error(nwind.pos(1), "NWIND must be 0..25 (the tables' dimension; got " + std::to_string(nw) + ")");
    } else if (nw > 0) {
        ojson w = ojson::object();
        for (const auto& [var, key] : {std::pair{"ALTTBL", "altitude_m"}, std::pair{"WTBL", "speed_m_s"},
                                       std::pair{"AZWTBL", "azimuth_deg"}}) {
            ojson a = ojson::array();
            for (int i = 1; i <= nw; ++i) a.push_back(V(var).at(i));
            w[key] = a;
            note_all(std::string("/wind/") + key, V(var), 1, static_cast<int>(nw), "");
        }
        doc["wind"] = w;
        prov_["/wind"] = {"NWIND", nwind.pos(1)};
    }
    for (const char* var : {"ALTTBL", "WTBL", "AZWTBL"}) {
        const Variable& v = V(var);
        for (int i = static_cast<int>(std::max(0L, nw)) + 1; i <= v.spec->dim1; ++i)
            if (v.is_given(i) && v.at(i) != 0.0) {
                warn(v.pos(i), elem_label(v, i) + " ignored: NWIND = " + std::to_string(nw) + " uses " +
                                   (nw == 0 ? "no wind table" : "the first " + std::to_string(nw) + " entries"));
                break;
            }
    }
}

bool Builder::read_structure(int& n_stages, int& n_events, std::vector<int>& stage_of) {
    // Stages and events from NOEVNT (events per stage, §9.2).
    const Variable& noevnt = V("NOEVNT");
    bool structure_ok = true;
    for (int k = 1; k <= noevnt.spec->dim1; ++k) {
        const auto n = integral(noevnt, k);
        if (!n) { structure_ok = false; continue; }
        if (*n < 0) {
            error(noevnt.pos(k), elem_label(noevnt, k) + " must be >= 0 (got " + std::to_string(*n) + ")");
            structure_ok = false;
        } else if (*n > 0) {
            if (k > 2) {
                error(noevnt.pos(k), elem_label(noevnt, k) + " = " + std::to_string(*n) +
                                         ": the case format has at most 2 stages (booster, orbiter)");
                structure_ok = false;
                continue;
            }
            if (k != n_stages + 1) {
                error(noevnt.pos(k), elem_label(noevnt, k) + " follows a stage with no thrust events");
                structure_ok = false;
            }
            n_stages = k;
            for (long e = 0; e < *n; ++e) stage_of.push_back(k);
            n_events += static_cast<int>(*n);
        }
    }
    if (n_stages == 0) {
        error(noevnt.first, noevnt.any_given() ? "NOEVNT gives no thrust events" :
                                                 "NOEVNT not given: it says how many thrust events each stage has (e.g. NOEVNT = 4, 1,)");
        structure_ok = false;
    }
    if (n_events > 15) {
        error(noevnt.first, "NOEVNT totals " + std::to_string(n_events) + " thrust events; at most 15 (the (15) arrays)");
        structure_ok = false;
    }
    return structure_ok;
}

void Builder::build_stages(ojson& doc, int n_stages) {
    const Variable& noevnt = V("NOEVNT");
    ojson stages = ojson::array();
    for (int s = 0; s < n_stages; ++s) stages.push_back(build_stage(s, n_stages));
    doc["stages"] = stages;
    prov_["/stages"] = {"NOEVNT", noevnt.first};
    for (const char* var : {"KP", "KY", "XLEN", "XREF", "ZREF"}) {
        const Variable& v = V(var);
        if (n_stages < 2 && v.is_given(2) && v.at(2) != 0.0)
            warn(v.pos(2), elem_label(v, 2) + " ignored: NOEVNT defines one stage");
    }
}

void Builder::build_srm(ojson& doc, int n_events) {
    // SRM: written when an event uses it or its tables are given.
    const Variable& jthr = V("JTHR");
    bool any_srm = false;
    for (int i = 1; i <= n_events; ++i) any_srm = any_srm || jthr.at(i) == 1.0;
    const Variable& ttb = V("SRMTTB");
    const Variable& ftb = V("SRMFTB");
    const Variable& dwtb = V("SRDWTB");
    if (any_srm || ttb.any_given() || ftb.any_given() || dwtb.any_given()) {
        ojson srm = ojson::object();
        put_if_changed(srm, "/srm", "exit_area_m2", "SRMAE");
        put_if_changed(srm, "/srm", "propellant_mass_kg", "SRMPRP");
        const int n = increasing_prefix(ttb);
        warn_beyond(ttb, 1, n, "not increasing: the SRM tables end at SRMTTB(" + std::to_string(n) + ")");
        for (const Variable* v : {&ftb, &dwtb})
            warn_beyond(*v, 1, n, "beyond the strictly increasing times SRMTTB(1.." + std::to_string(n) + ")");
        for (const auto& [v, key] : {std::pair{&ttb, "time_s"}, std::pair{&ftb, "thrust_sl_N"},
                                     std::pair{&dwtb, "mass_overboard_kg"}}) {
            ojson a = ojson::array();
            for (int i = 1; i <= n; ++i) a.push_back(si(*v, i));
            srm[key] = a;
            note_all(std::string("/srm/") + key, *v, 1, n, "");
        }
        const Variable& x = V("SRXGP");
        const Variable& y = V("SRYGP");
        const Variable& z = V("SRZGP");
        int ng = 0;
        for (int i = 1; i <= x.spec->dim1; ++i)
            if (x.at(i) != 0.0 || y.at(i) != 0.0 || z.at(i) != 0.0) ng = i;
        if (ng > 0) {
            ojson g = ojson::array();
            for (int i = 1; i <= ng; ++i) {
                g.push_back({{"x_m", x.at(i)}, {"y_m", y.at(i)}, {"z_m", z.at(i)}});
                prov_["/srm/gimbal_points/" + std::to_string(i - 1)] = {"SRXGP/SRYGP/SRZGP(" + std::to_string(i) + ")", x.pos(i)};
            }
            srm["gimbal_points"] = g;
        }
        prov_["/srm/gimbal_points"] = {"SRXGP/SRYGP/SRZGP", x.first};
        const Variable& ax = V("SRXCGF");
        const Variable& az = V("SRZCGF");
        if (ax.at(1) != 0.0 || az.at(1) != 0.0) {
            srm["aim_point_m"] = {{"x", ax.at(1)}, {"z", az.at(1)}};
            note("/srm/aim_point_m/x", ax, 1);
            note("/srm/aim_point_m/z", az, 1);
        }
        prov_["/srm/aim_point_m"] = {"SRXCGF/SRZCGF", ax.first};
        // A deck is the manual's input: its SRM tables are interpolated as SPLIN2 did
        // (one spline through the table, §6.3.26), not as the schema's linear preset.
        srm["interpolation"] = "splin2";
        doc["srm"] = srm;
    }
    prov_["/srm"] = {"JTHR", jthr.first};
}

void Builder::build_parallel_burn(ojson& doc) {
    const Variable& nparbn = V("NPARBN");
    if (const auto pb = integral(nparbn, 1); pb && *pb != 0) {
        if (*pb != 1) error(nparbn.pos(1), "NPARBN must be 0 or 1 (got " + std::to_string(*pb) + ")");
        doc["parallel_burn"] = true;
        note("/parallel_burn", nparbn, 1);
    }
}

void Builder::build_control(ojson& doc, int n_stages) {
    // Control (Table 9-11).
    ojson control = ojson::object();
    put_if_changed(control, "/control", "vertical_rise_end_s", "TLIFT");
    const Variable& ttilt = V("TTILT");
    if (ttilt.at(1) != 0.0) {
        control["tilt_end_s"] = ttilt.at(1);
        note("/control/tilt_end_s", ttilt, 1);
    }
    prov_["/control/tilt_end_s"] = {ttilt.is_given(1) ? "TTILT" : "TTILT (preset 0: none)", ttilt.first};
    const Variable& kdb = V("KDB");
    if (kdb.at(19) == 1.0 && n_stages == 2) {  // §9.1.3.5: KDB(19) = 1 makes chi_p discontinuous at staging
        control["discontinuous_pitch_at_staging"] = true;
        note("/control/discontinuous_pitch_at_staging", kdb, 19);
    }
    const Variable& fact = V("FACT");
    if (fact.at(1) != -1.0) {
        const double f = fact.at(1);
        const char* mode = f == 1.0 ? "zero_normal_force" : f == 2.0 ? "zero_alpha" : f == 3.0 ? "mach_schedule" : nullptr;
        if (!mode) error(fact.pos(1), "FACT must be -1, 1, 2 or 3 (got " + fmt(f) + ")");
        else control["alpha_mode"] = mode;
        note("/control/alpha_mode", fact, 1);
    }
    prov_["/control/alpha_mode"] = {fact.is_given(1) ? "FACT" : "FACT (preset -1)", fact.first};
    put_if_changed(control, "/control", "q_alpha_limit_Pa_deg", "QALPM");
    put_if_changed(control, "/control", "q_beta_limit_Pa_deg", "QBETAM");
    const Variable& mombal = V("MOMBAL");
    if (const auto mb = integral(mombal, 1); mb && *mb != 0) {
        control["moment_balance"] = *mb;
        note("/control/moment_balance", mombal, 1);
    }
    put_if_changed(control, "/control", "relative_velocity_cutoff_m_s", "VRCUT");
    if (!control.empty()) doc["control"] = control;
}

void Builder::check_jump() {
    const Variable& jump = V("JUMP");
    if (jump.at(1) != 1.0)
        error(jump.pos(1), "JUMP = " + fmt(jump.at(1)) +
                               ": jump starts are not imported (VIV's components W,U,V,X,Y,Z and units depend on VIV(7)); "
                               "import with JUMP = 1 and write jump_start in the case JSON");
}

void Builder::build_payload(ojson& doc) {
    ojson payload = ojson::object();
    put_if_changed(payload, "/payload", "fpr_fraction", "FPRFAC");
    put_if_changed(payload, "/payload", "tank_scale", "SCALE");
    put_if_changed(payload, "/payload", "constant_tank_mass_kg", "CTNKWT");
    put_if_changed(payload, "/payload", "oms_delta_v_m_s", "DVOMS");
    put_if_changed(payload, "/payload", "oms_isp_s", "OMSISP");
    put_if_changed(payload, "/payload", "constant_orbiter_mass_kg", "CORBWT");
    put_if_changed(payload, "/payload", "residual_scale", "SCRSD");
    put_if_changed(payload, "/payload", "constant_residual_mass_kg", "CRSDWT");
    put_if_changed(payload, "/payload", "booster_isp_s", "VISPB");
    put_if_changed(payload, "/payload", "orbiter_isp_s", "VISPO");
    if (!payload.empty()) doc["payload"] = payload;
}

void Builder::build_flyback(ojson& doc) {
    ojson flyback = ojson::object();
    const Variable& kback = V("KBACK");
    if (const auto kb = integral(kback, 1); kb && *kb != 0) {
        if (*kb != 1) error(kback.pos(1), "KBACK must be 0 or 1 (got " + std::to_string(*kb) + ")");
        flyback["enabled"] = true;
        note("/flyback/enabled", kback, 1);
        // The range table is ASIMP's empirical data, not a namelist input (Appendix E).
        prov_["/flyback"] = {"KBACK (the flyback range table is not a namelist input: add it to the JSON)", kback.pos(1)};
    }
    put_if_changed(flyback, "/flyback", "lift_to_drag", "BLOD");
    put_if_changed(flyback, "/flyback", "tsfc_per_hour", "SFC");
    put_if_changed(flyback, "/flyback", "cruise_speed_m_s", "VCRUS");
    put_if_changed(flyback, "/flyback", "headwind_m_s", "HEDWND");
    put_if_changed(flyback, "/flyback", "engine_out_fraction", "EOPCT");
    put_if_changed(flyback, "/flyback", "go_around_fraction", "GAFFCT");
    put_if_changed(flyback, "/flyback", "landed_mass_kg", "WTLAND");
    if (!flyback.empty()) doc["flyback"] = flyback;
}

void Builder::build_integrator(ojson& doc) {
    const Variable& kind = V("KIND");
    if (const auto k = integral(kind, 1); k && *k != 1) {
        if (*k == 2 || *k == 3) {
            doc["integrator"] = {{"method", "rk4"}};
            note("/integrator/method", kind, 1);
            if (*k == 3)
                warn(kind.pos(1), "KIND = 3 (fixed-step Adams-Moulton) has no equivalent; imported as \"rk4\", the fixed-step method with STEP");
        } else {
            error(kind.pos(1), "KIND must be 1, 2 or 3 (got " + std::to_string(*k) + ")");
        }
    }
}

ojson Builder::build() {
    ojson doc = ojson::object();
    doc["schema_version"] = 1;
    build_identity(doc);
    build_earth(doc);
    build_launch(doc);
    build_wind(doc);

    int n_stages = 0, n_events = 0;
    std::vector<int> stage_of;
    if (!read_structure(n_stages, n_events, stage_of)) return doc;
    build_stages(doc, n_stages);
    build_srm(doc, n_events);

    const Variable& noevnt = V("NOEVNT");
    doc["thrust_events"] = build_events(n_events, stage_of);
    prov_["/thrust_events"] = {"NOEVNT", noevnt.first};

    build_parallel_burn(doc);
    build_control(doc, n_stages);
    check_jump();
    build_payload(doc);
    build_flyback(doc);
    build_optimization(doc, n_events);
    build_integrator(doc);

    const Variable& last = V("LAST");
    (void)last;
    warn_ignored();
    return doc;
}

}  // namespace

bool ImportResult::ok() const {
    return !case_json.is_null() &&
           std::none_of(diagnostics.begin(), diagnostics.end(), [](const Diagnostic& d) { return !d.warning; });
}

ImportResult import_deck(std::string_view text, const ImportOptions& options) {
    ImportResult r;
    Deck deck = parse_deck(text);
    r.diagnostics = deck.diagnostics;
    std::vector<const Group*> cases;
    for (const auto& g : deck.groups)
        if (g.name == "INPUT") cases.push_back(&g);
    r.case_count = static_cast<int>(cases.size());
    if (!deck.ok()) return r;
    if (cases.empty()) {
        r.diagnostics.push_back({{}, "no $INPUT group: a RAGMOP deck starts each case with $INPUT and ends it with $END", false});
        return r;
    }
    int n = options.case_number;
    if (n == 0) {
        n = 1;
        if (cases.size() > 1)
            r.diagnostics.push_back({cases[1]->pos,
                                     "the deck holds " + std::to_string(cases.size()) +
                                         " cases ($INPUT groups); case 1 imported (use --case N for another)",
                                     true});
    }
    if (n < 1 || n > static_cast<int>(cases.size())) {
        r.diagnostics.push_back({{}, "case " + std::to_string(n) + " requested but the deck holds " +
                                         std::to_string(cases.size()) + " $INPUT group" + (cases.size() == 1 ? "" : "s"),
                                 false});
        return r;
    }

    // Presets, then each case's changes in turn (§9.4.2: later cases change the preceding one).
    std::map<std::string, Variable> state;
    for (const auto& spec : variable_table()) state.emplace(std::string(spec.name), preset_variable(spec));
    for (int c = 0; c < n; ++c) {
        for (const auto& [name, v] : cases[static_cast<std::size_t>(c)]->vars) {
            Variable& s = state.at(name);
            if (s.first.line == 0 || c == n - 1) s.first = v.first;
            if (v.spec->type == VarType::Text) {
                if (v.given[0]) { s.text = v.text; s.given[0] = 1; s.where[0] = v.where[0]; }
                continue;
            }
            for (std::size_t i = 0; i < v.values.size(); ++i)
                if (v.given[i]) {
                    s.values[i] = v.values[i];
                    s.given[i] = 1;
                    s.where[i] = v.where[i];
                }
        }
    }
    const Variable& last = state.at("LAST");
    if (last.is_given(1) && last.at(1) > 1 && static_cast<std::size_t>(last.at(1)) != cases.size())
        r.diagnostics.push_back({last.pos(1), "LAST = " + std::to_string(static_cast<long>(last.at(1))) +
                                                  " but the deck holds " + std::to_string(cases.size()) +
                                                  " $INPUT groups; the groups are what is read", true});

    std::vector<Diagnostic> diags;
    Builder b(state, diags, options, n);
    ojson doc = b.build();
    r.diagnostics.insert(r.diagnostics.end(), diags.begin(), diags.end());
    const bool build_ok = std::none_of(diags.begin(), diags.end(), [](const Diagnostic& d) { return !d.warning; });
    if (!build_ok) return r;

    // The project's validator on the result; each problem traced to its namelist source.
    const nlohmann::json plain = nlohmann::json::parse(doc.dump());
    const auto issues = validate_case(plain);
    const auto& prov = b.provenance();
    for (const auto& issue : issues) {
        std::string ptr = issue.pointer;
        const Prov* found = nullptr;
        while (true) {
            auto it = prov.find(ptr);
            if (it != prov.end()) { found = &it->second; break; }
            const auto slash = ptr.rfind('/');
            if (slash == std::string::npos || ptr.empty()) break;
            ptr.resize(slash);
        }
        const std::string where = issue.pointer.empty() ? "/" : issue.pointer;
        if (found)
            r.diagnostics.push_back({found->pos, found->label + " (" + where + "): " + issue.message, false});
        else
            r.diagnostics.push_back({{}, where + ": " + issue.message, false});
    }
    if (issues.empty()) r.case_json = std::move(doc);
    return r;
}

ImportResult import_deck_file(const std::string& path, ImportOptions options) {
    options.source = path;
    // A deck is cards of 80 columns: 4 MiB is 50 000 cards, far beyond any case. The
    // bound holds before anything is kept (a pipe or /dev/zero has no size to ask).
    constexpr std::size_t kMaxDeckBytes = 4 * 1024 * 1024;
    std::string text;
    try {
        text = read_bounded_file(path, kMaxDeckBytes, "50 000 cards");
    } catch (const InputTooLarge&) {
        ImportResult r;
        r.diagnostics.push_back({{}, "the deck is more than " + std::to_string(kMaxDeckBytes) + " bytes; at most " +
                                         std::to_string(kMaxDeckBytes) + " (50 000 cards) are read",
                                 false});
        return r;
    } catch (const std::exception&) {
        ImportResult r;
        r.diagnostics.push_back({{}, "cannot read the deck", false});
        return r;
    }
    return import_deck(text, options);
}

}  // namespace ragmop::namelist
