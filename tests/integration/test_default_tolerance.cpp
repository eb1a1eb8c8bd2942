// The default convergence test means optimal: every shipped case converged with the
// default tolerances (first-order measure 1e-5 and predicted gain 1e-6 of the payoff),
// then again with optimality_tolerance 1e-8, reaches the same payoff at the targets
// (φ − Σ tf_i e_i) within 0.001 % — the bar the default gain tolerance was chosen for
// (measured: SQP within 2e-7 relative on every case; before the gain test the
// three-stage example stopped 48 kg, 0.033 %, short). Embedded evaluator, two slots.
//
// Gradient projection is compared on the cases where it converges with the default
// test (the §9.5 sample, both two-stage demos, the max-q demo and the three-stage
// example). At 1e-8 its QY search reaches the central-difference noise floor first
// (measure 2e-7 on the demo, 4e-7 on the wind-axis demo, 5e-6 on the sample) and ends
// `stalled` with no descent: the point it stalls at is what is compared. On the poor
// nominal it reaches NMAX 30 (README "Choosing the method").
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "ragmop/app/local_evaluator.hpp"
#include "ragmop/io/case_json.hpp"
#include "ragmop/optimizer/optimizer.hpp"
#include "ragmop/problem/case_problem.hpp"

using namespace ragmop;
using optimizer::Method;
using optimizer::OptimizationResult;
using optimizer::OptimizationStatus;

namespace {

OptimizationResult optimise(const std::string& file, Method method, double optimality_tolerance) {
    const CaseSettings settings =
        case_from_json(read_json_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + file));
    const CaseProblem cp(settings);
    auto evaluator = make_local_evaluator(settings, 2);
    optimizer::OptimizerOptions options;
    options.method = method;
    if (optimality_tolerance > 0.0) options.optimality_tolerance = optimality_tolerance;
    return optimizer::optimize(cp.problem(), *evaluator, options);
}

void expect_default_is_optimal(const std::string& file, Method method) {
    const OptimizationResult d = optimise(file, method, 0.0);
    ASSERT_EQ(d.status, OptimizationStatus::Converged) << file << ": " << d.message;
    ASSERT_TRUE(d.payoff_at_targets) << file;
    ASSERT_TRUE(d.optimality) << file;
    const OptimizationResult tight = optimise(file, method, 1e-8);
    if (method == Method::Sqp) ASSERT_EQ(tight.status, OptimizationStatus::Converged) << file << ": " << tight.message;
    else
        ASSERT_TRUE(tight.status == OptimizationStatus::Converged || tight.status == OptimizationStatus::Stalled)
            << file << ": " << tight.message;
    ASSERT_TRUE(tight.payoff_at_targets) << file;
    const double a = *d.payoff_at_targets, b = *tight.payoff_at_targets;
    EXPECT_LE(std::abs(a - b), 1e-5 * std::abs(b))
        << file << " " << optimizer::to_string(method) << ": default " << a << " (" << d.message << "), 1e-8 " << b
        << " (" << tight.message << ")";
}

}  // namespace

TEST(DefaultTolerance, SqpIsOptimalOnEveryShippedCase) {
    for (const char* file : {"shuttle-1972-sample.json", "shuttle-1972-sample-poor-nominal.json", "two-stage-demo.json",
                             "two-stage-demo-max-q.json", "two-stage-demo-wind-axis.json", "three-stage-example.json"})
        expect_default_is_optimal(file, Method::Sqp);
}

TEST(DefaultTolerance, GradientProjectionIsOptimalWhereItConverges) {
    for (const char* file : {"shuttle-1972-sample.json", "two-stage-demo.json", "two-stage-demo-max-q.json",
                             "two-stage-demo-wind-axis.json", "three-stage-example.json"})
        expect_default_is_optimal(file, Method::GradientProjection);
}

// Where gradient projection's measure can reach 1e-7 (below the noise floor of the
// demos' QY search it cannot, see above) it converges there, within 1e-6 of the 1e-8
// answer: the three-stage example and the max-q demo (measured 147 046.005 and
// 5 585.429 kg at the targets).
TEST(DefaultTolerance, GradientProjectionConvergesAtTolerance1e7WhereTheNoiseAllows) {
    for (const char* file : {"three-stage-example.json", "two-stage-demo-max-q.json"}) {
        const OptimizationResult r = optimise(file, Method::GradientProjection, 1e-7);
        ASSERT_EQ(r.status, OptimizationStatus::Converged) << file << ": " << r.message;
        const OptimizationResult tight = optimise(file, Method::GradientProjection, 1e-8);
        ASSERT_TRUE(r.payoff_at_targets && tight.payoff_at_targets) << file;
        EXPECT_LE(std::abs(*r.payoff_at_targets - *tight.payoff_at_targets), 1e-6 * std::abs(*tight.payoff_at_targets))
            << file << ": 1e-7 " << *r.payoff_at_targets << ", 1e-8 " << *tight.payoff_at_targets;
    }
}

// On the §9.5 sample the converged point's predicted gain is below 1e-6 of the payoff,
// and it is what it predicts: a tighter run gains less than that bound allows.
TEST(DefaultTolerance, SamplePredictedGainIsSmallAtTheOptimum) {
    const OptimizationResult r = optimise("shuttle-1972-sample.json", Method::Sqp, 0.0);
    ASSERT_EQ(r.status, OptimizationStatus::Converged) << r.message;
    ASSERT_TRUE(r.optimality);
    EXPECT_TRUE(r.optimality->predicted_gain_known);
    EXPECT_LT(r.optimality->predicted_gain, 1e-6 * std::abs(r.payoff)) << r.message;
    EXPECT_NE(r.message.find("predicted gain"), std::string::npos) << r.message;
}
