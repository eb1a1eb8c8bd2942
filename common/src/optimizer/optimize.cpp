#include <stdexcept>

#include "ragmop/optimizer/optimizer.hpp"
#include "ragmop/optimizer/sqp.hpp"

namespace ragmop::optimizer {

const char* to_string(Method method) {
    switch (method) {
        case Method::GradientProjection: return "gradient_projection";
        case Method::Sqp: return "sqp";
    }
    return "gradient_projection";
}

const char* to_string(ConvergenceTest test) {
    switch (test) {
        case ConvergenceTest::FirstOrder: return "first_order";
        case ConvergenceTest::Pcon: return "pcon";
    }
    return "first_order";
}

OptimizationResult optimize(const OptimizationProblem& problem, Evaluator& evaluator,
                            const OptimizerOptions& options, const ProgressCallback& progress) {
    switch (options.method) {
        case Method::GradientProjection: return Optimizer(options).run(problem, evaluator, progress);
        case Method::Sqp: return run_sqp(problem, evaluator, options, progress);
    }
    throw std::invalid_argument("unknown optimization method");
}

}  // namespace ragmop::optimizer
