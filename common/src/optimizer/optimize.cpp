#include <stdexcept>

#include "ragmop/optimizer/optimizer.hpp"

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
        case Method::Sqp: break;
    }
    throw std::invalid_argument("optimization.method \"sqp\" is not built yet");
}

}  // namespace ragmop::optimizer
