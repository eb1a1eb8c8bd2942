// Case JSON optimisation keys (io/case_optimization_limits.hpp): inequality constraints,
// parameter bounds and scales, optimization.method and optimization.convergence, with
// their presets and their problems reported at their JSON pointers; and their mapping
// onto the optimizer's problem (CaseProblem).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <nlohmann/json.hpp>
#include <string>

#include "ragmop/evaluation/functions.hpp"
#include "ragmop/io/case_json.hpp"
#include "validation_issues.hpp"
#include "ragmop/problem/case_problem.hpp"

namespace {

using ragmop::test::dump;
using ragmop::test::has_issue;

using nlohmann::json;
using ragmop::ValidationIssue;

constexpr double kDeg = std::numbers::pi / 180.0;
const std::filesystem::path kSource = RAGMOP_SOURCE_DIR;

json demo() { return ragmop::read_json_file((kSource / "configs/cases/two-stage-demo.json").string()); }

}  // namespace

TEST(CaseLimits, PresetsAreSqpFirstOrderAndNoBounds) {
    const ragmop::CaseSettings cs = ragmop::case_from_json(demo());
    const ragmop::OptimizationSettings& o = *cs.optimization;
    EXPECT_EQ(o.method, ragmop::OptimizationMethod::Sqp);  // chosen by bench_optimize (README)
    EXPECT_EQ(o.convergence_test, ragmop::ConvergenceTestKind::FirstOrder);
    EXPECT_DOUBLE_EQ(o.optimality_tolerance, 1e-5);
    EXPECT_DOUBLE_EQ(o.gain_tolerance, 1e-6);
    EXPECT_DOUBLE_EQ(o.pcon_tolerance, 0.025);
    EXPECT_EQ(o.broyden_iterations, 0);  // a gradient batch at every iterate
    ASSERT_EQ(o.limits.size(), o.parameters.size());
    for (const auto& l : o.limits) EXPECT_FALSE(l.lower || l.upper || l.scale);
    for (const auto& f : o.terminal) EXPECT_FALSE(f.is_inequality());
}

TEST(CaseLimits, InequalitiesBoundsScalesMethodAndConvergenceLoad) {
    json doc = demo();
    json& o = doc["optimization"];
    o["terminal"].push_back({{"name", "max_dynamic_pressure"}, {"upper", 30000.0}, {"tolerance", 50.0}});
    o["terminal"].push_back({{"name", "max_q_alpha"}, {"lower", 10.0}, {"upper", 5000.0}, {"tolerance", 5.0}});
    o["terminal"].push_back({{"code", 24}, {"lower", 150000.0}, {"tolerance", 100.0}});
    o["bounds"] = {{"CPTBL(2)", {{"lower", 10.0}, {"upper", 40.0}}}, {"TAUT(2)", {{"upper", 1000.0}}}};
    o["scales"] = {{"CPTBL(3)", 0.5}};
    o["method"] = "sqp";
    o["broyden_iterations"] = 3;
    o["convergence"] = {{"test", "pcon"}, {"pcon_tolerance", 0.01}, {"optimality_tolerance", 1e-7}, {"gain_tolerance", 1e-8}};
    const auto issues = ragmop::validate_case(doc);
    ASSERT_TRUE(issues.empty()) << dump(issues);
    const ragmop::CaseSettings cs = ragmop::case_from_json(doc);
    const ragmop::OptimizationSettings& s = *cs.optimization;
    EXPECT_EQ(s.method, ragmop::OptimizationMethod::Sqp);
    EXPECT_EQ(s.convergence_test, ragmop::ConvergenceTestKind::Pcon);
    EXPECT_DOUBLE_EQ(s.pcon_tolerance, 0.01);
    EXPECT_DOUBLE_EQ(s.optimality_tolerance, 1e-7);
    EXPECT_DOUBLE_EQ(s.gain_tolerance, 1e-8);
    EXPECT_EQ(s.broyden_iterations, 3);
    ASSERT_EQ(s.terminal.size(), 6u);
    EXPECT_FALSE(s.terminal[3].lower);
    EXPECT_DOUBLE_EQ(*s.terminal[3].upper, 30000.0);
    // max_q_alpha is given in Pa·deg and held in Pa·rad (SI).
    EXPECT_NEAR(*s.terminal[4].lower, 10.0 * kDeg, 1e-15);
    EXPECT_NEAR(*s.terminal[4].upper, 5000.0 * kDeg, 1e-12);
    EXPECT_NEAR(s.terminal[4].tolerance, 5.0 * kDeg, 1e-15);
    EXPECT_EQ(s.terminal[5].code, ragmop::kFnPerigeeAltitude);
    EXPECT_DOUBLE_EQ(*s.terminal[5].lower, 150000.0);
    // Limits in KDB order: TAUT(2), CPTBL(2), CPTBL(3), CPOTBL(1), CPOTBL(2).
    ASSERT_EQ(s.limits.size(), 5u);
    EXPECT_FALSE(s.limits[0].lower);
    EXPECT_DOUBLE_EQ(*s.limits[0].upper, 1000.0);
    EXPECT_DOUBLE_EQ(*s.limits[1].lower, 10.0);
    EXPECT_DOUBLE_EQ(*s.limits[1].upper, 40.0);
    EXPECT_DOUBLE_EQ(*s.limits[2].scale, 0.5);

    // Onto the optimizer's problem: senses, bounds and scales in the optimizer's units
    // (degrees, Pa·deg for q alpha).
    const ragmop::CaseProblem cp(cs);
    const auto& pr = cp.problem();
    using ragmop::optimizer::ConstraintSense;
    EXPECT_EQ(pr.constraints[0].sense, ConstraintSense::Equal);
    EXPECT_EQ(pr.constraints[3].sense, ConstraintSense::AtMost);
    EXPECT_DOUBLE_EQ(*pr.constraints[3].upper, 30000.0);
    EXPECT_EQ(pr.constraints[4].sense, ConstraintSense::Range);
    EXPECT_NEAR(*pr.constraints[4].lower, 10.0, 1e-12);
    EXPECT_NEAR(*pr.constraints[4].upper, 5000.0, 1e-9);
    EXPECT_EQ(pr.constraints[4].unit, "Pa*deg");
    EXPECT_EQ(pr.constraints[5].sense, ConstraintSense::AtLeast);
    EXPECT_DOUBLE_EQ(*pr.parameters[1].lower, 10.0);
    EXPECT_DOUBLE_EQ(*pr.parameters[1].upper, 40.0);
    // TAUT(2)'s 1000 s gives way to the tighter depletion bound: the 25 t
    // stage-2 load lasts 338.33 s at 73.8925 kg/s.
    EXPECT_DOUBLE_EQ(*pr.parameters[0].upper, 25000.0 / 73.8925 * (1.0 - 1e-7));
    EXPECT_DOUBLE_EQ(*pr.parameters[2].scale, 0.5);
    EXPECT_FALSE(pr.parameters[3].scale);
}

TEST(CaseLimits, BadKeysAreReportedAtTheirPointers) {
    json doc = demo();
    json& o = doc["optimization"];
    o["terminal"][0]["upper"] = 8000.0;  // target and a bound
    o["terminal"].push_back({{"name", "max_dynamic_pressure"}, {"tolerance", 50.0}});  // neither
    o["terminal"].push_back({{"name", "apogee_altitude"}, {"lower", 300e3}, {"upper", 200e3}, {"tolerance", 1.0}});
    o["bounds"] = {{"CPTBL(2)", {{"lower", 10.0}, {"upper", 0.0}}},   // reversed
                   {"CPTBL(3)", {{"lower", 80.0}}},                   // the nominal is below
                   {"CPOTBL(2)", {{"upper", -80.0}}},                 // the nominal is above
                   {"AZ", {{"lower", 0.0}}},                          // not optimised
                   {"CPOTBL(1)", json::object()}};                    // no bound at all
    o["scales"] = {{"W01", 10.0}, {"CPTBL(2)", 0.0}};
    o["method"] = "newton";
    o["broyden_iterations"] = -1;
    o["convergence"] = {{"test", "kkt"}, {"optimality_tolerance", -1.0}, {"gain_tolerance", 0.0}};
    const auto issues = ragmop::validate_case(doc);
    const std::string p = "/optimization";
    EXPECT_TRUE(has_issue(issues, p + "/terminal/0", "not both")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/terminal/3/target", "needs target")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/terminal/4/lower", "must be below upper")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/bounds/CPTBL(2)/lower", "must be below upper")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/bounds/CPTBL(3)", "is below its bound lower")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/bounds/CPOTBL(2)", "is above its bound upper")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/bounds/AZ", "not an optimised parameter")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/bounds/CPOTBL(1)", "")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/scales/W01", "not an optimised parameter")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/scales/CPTBL(2)", "")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/method", "")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/broyden_iterations", "between 0 and 100")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/convergence/test", "")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/convergence/optimality_tolerance", "")) << dump(issues);
    EXPECT_TRUE(has_issue(issues, p + "/convergence/gain_tolerance", "")) << dump(issues);
}

TEST(CaseLimits, InequalitiesDoNotCountAgainstTheParameters) {
    // Five parameters: three equalities plus three inequalities is a valid problem (the
    // restoration step needs more parameters than EQUALITY constraints only).
    json doc = demo();
    json& t = doc["optimization"]["terminal"];
    t.push_back({{"name", "max_dynamic_pressure"}, {"upper", 30000.0}, {"tolerance", 50.0}});
    t.push_back({{"name", "max_axial_acceleration"}, {"upper", 6.0}, {"tolerance", 0.01}});
    t.push_back({{"name", "perigee_altitude"}, {"lower", 100e3}, {"tolerance", 100.0}});
    EXPECT_TRUE(ragmop::validate_case(doc).empty()) << dump(ragmop::validate_case(doc));
    json six = doc;
    six["optimization"]["terminal"].push_back({{"name", "inclination"}, {"target", 28.5}, {"tolerance", 0.01}});
    six["optimization"]["terminal"].push_back({{"name", "energy"}, {"target", -6e7}, {"tolerance", 1e3}});
    six["optimization"]["terminal"].push_back({{"name", "eccentricity"}, {"target", 0.0}, {"tolerance", 1e-3}});
    EXPECT_TRUE(has_issue(ragmop::validate_case(six), "/optimization/parameters", "equality constraints"))
        << dump(ragmop::validate_case(six));
}
