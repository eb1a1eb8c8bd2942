// The case rebuilt for a trajectory of pointer design variables checks each trial value
// as the edited file would be checked: a value outside its field's range, on an
// exclusive bound or not finite fails with exactly the issues `ragmop validate` gives
// the edited file (the field's pointer and its accepted range), a value that breaks a
// rule across fields (a time table no longer increasing) too, and a value that passes
// flies as the edited file — also after failed and other trials of the same builder.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "ragmop/io/case_json.hpp"
#include "ragmop/problem/case_problem.hpp"
#include "flies_as_edited.hpp"
#include "validation_issues.hpp"

namespace {

using nlohmann::json;
using ragmop::test::dump;

const std::filesystem::path kSource = RAGMOP_SOURCE_DIR;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The two-stage demo with three pointer design variables: an inclusive range
// [-360, 360] deg, an exclusive minimum 0 kg, and a pitch table time (strictly increasing
// with its neighbours 0 s and 100 s: a rule of the consistency checker, not the schema).
const std::vector<std::string> kPointers = {"/launch/azimuth_deg", "/launch/liftoff_mass_kg",
                                            "/stages/0/pitch/time_s/1"};
const std::vector<double> kNominal = {90.0, 120000.0, 40.0};

json demo_with_pointers() {
    json d = ragmop::read_json_file((kSource / "configs/cases/two-stage-demo.json").string());
    for (const auto& p : kPointers) d["optimization"]["parameters"].push_back(p);
    return d;
}

std::vector<ragmop::ValidationIssue> issues_of_build(const ragmop::CaseSettings& cs, const std::vector<double>& v) {
    try {
        (void)cs.optimization->case_builder->build(v);
    } catch (const ragmop::CaseError& e) {
        return e.issues();
    }
    return {};
}

TEST(PointerCaseBuilder, TrialValueOutsideItsFieldsRangeFailsAsTheEditedFile) {
    const json d = demo_with_pointers();
    const ragmop::CaseSettings cs = ragmop::case_from_json(d);
    ASSERT_TRUE(cs.optimization && cs.optimization->case_builder);
    struct Trial {
        std::size_t at;  // which pointer
        double value;
        bool valid;
    };
    const std::vector<Trial> trials = {
        {0, 361.0, false},  {0, -360.5, false}, {0, 360.0, true},   {0, -360.0, true},   {0, 359.9, true},
        {0, kNaN, false},   {0, kInf, false},   {0, -kInf, false},  {1, 0.0, false},     {1, -1.0, false},
        {1, 1e-300, true},  {1, kInf, false},   {2, 150.0, false},  {2, 100.0, false},   {2, 99.0, true},
        {2, -1e-9, false},  {2, kNaN, false},
    };
    for (const Trial& t : trials) {
        std::vector<double> values = kNominal;
        values[t.at] = t.value;
        json edited = d;
        edited[json::json_pointer(kPointers[t.at])] = t.value;
        const auto expected = ragmop::validate_case(edited);
        const auto got = issues_of_build(cs, values);
        const std::string label = kPointers[t.at] + " = " + std::to_string(t.value);
        EXPECT_EQ(dump(got), dump(expected)) << label;
        EXPECT_EQ(got.empty(), t.valid) << label << "\n" << dump(got);
        // The field is named (not only the design-variable entry): the range's field
        // itself; for the table, the entry after the moved time.
        const std::string named = t.at == 2 && t.value > 40.0 ? "/stages/0/pitch/time_s/2" : kPointers[t.at];
        if (!t.valid) {
            EXPECT_TRUE(ragmop::test::has_issue(got, named, "")) << label << "\n" << dump(got);
        }
    }
    // The wording a user sees, pinned for one field (the schema's range).
    std::vector<double> values = kNominal;
    values[0] = 400.0;
    EXPECT_EQ(dump(issues_of_build(cs, values)), "/launch/azimuth_deg: must be between -360 and 360 (got 400.0)\n");
    values = kNominal;
    values[1] = -5.0;
    EXPECT_EQ(dump(issues_of_build(cs, values)), "/launch/liftoff_mass_kg: must be > 0 (got -5.0)\n");
}

// Through the optimizer's door: the trajectory fails with the message naming the field.
TEST(PointerCaseBuilder, TrajectoryAtABadTrialValueFailsNamingTheField) {
    const ragmop::CaseProblem cp(ragmop::case_from_json(demo_with_pointers()));
    std::vector<double> x;
    for (const auto& p : cp.problem().parameters) x.push_back(p.initial);
    ASSERT_EQ(x.size(), 5u + kPointers.size());
    ragmop::TrajectoryEngine engine;
    x[x.size() - 3] = 720.0;
    const auto bad = cp.evaluate(x, engine);
    EXPECT_FALSE(bad.ok);
    EXPECT_NE(bad.failure.find("/launch/azimuth_deg: must be between -360 and 360 (got 720.0)"), std::string::npos)
        << bad.failure;
}

// A builder reuses its documents between trials: a trial flown after a failed one and
// after another value flies as the edited file, bit for bit.
TEST(PointerCaseBuilder, TrialAfterOtherTrialsFliesAsTheEditedFile) {
    const json d = demo_with_pointers();
    const ragmop::CaseProblem cp(ragmop::case_from_json(d));
    std::vector<double> x;
    for (const auto& p : cp.problem().parameters) x.push_back(p.initial);
    ragmop::TrajectoryEngine engine;
    const std::size_t first = x.size() - kPointers.size();
    auto at = [&](const std::vector<double>& values) {
        std::vector<double> y = x;
        for (std::size_t i = 0; i < values.size(); ++i) y[first + i] = values[i];
        return y;
    };
    const std::vector<double> moved = {91.5, 119500.0, 42.0};
    EXPECT_FALSE(cp.evaluate(at({91.5, -1.0, 150.0}), engine).ok);
    EXPECT_TRUE(cp.evaluate(at({89.0, 121000.0, 38.0}), engine).ok);
    const auto flown = cp.evaluate(at(moved), engine);
    ASSERT_TRUE(flown.ok) << flown.failure;
    json edited = d;
    for (std::size_t i = 0; i < kPointers.size(); ++i) edited[json::json_pointer(kPointers[i])] = moved[i];
    EXPECT_TRUE(ragmop::test::expect_flies_as_edited(edited, at(moved), flown, engine));
}

}  // namespace
