// The right-hand side, the root functions and the step loop of a flight allocate nothing:
// every allocation of a flight is per flight or per event (set-up, messages, the event
// records), so a flight that takes several times the steps makes the same allocations.
// Counted by replacing the global operator new of this test binary (it forwards to
// malloc and counts only while a test asks it to, on the asking thread).
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <string>

#include "ragmop/io/case_json.hpp"
#include "ragmop/trajectory/engine.hpp"

namespace {

thread_local bool counting = false;
thread_local long allocations = 0;

}  // namespace

void* operator new(std::size_t size) {
    if (counting) ++allocations;
    if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace ragmop;

// The allocations of one flight, and the flight.
long counted_flight(TrajectoryEngine& engine, const Vehicle& v, FlightResult& r) {
    allocations = 0;
    counting = true;
    r = engine.fly(v, v.nominal_parameters(), FlightOptions{false, false});
    counting = false;
    return allocations;
}

}  // namespace

TEST(FlightAllocations, NoneInTheRightHandSideOrPerStep) {
    for (const char* file : {"shuttle-1972-sample.json", "two-stage-demo.json", "three-stage-example.json"}) {
        CaseSettings cs = load_case_file(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/" + file);
        const Vehicle v(cs);
        // Far fewer steps, the same events: Adams at a looser tolerance, RK4 at a longer step.
        cs.integrator.relative_tolerance *= 1e4;
        for (ThrustEventSettings& ev : cs.events) ev.step_s *= 4.0;
        const Vehicle loose(cs);
        TrajectoryEngine engine;
        FlightResult r, r_loose;
        counted_flight(engine, v, r);  // the engine's integrator memory is made by its first flight
        const long n = counted_flight(engine, v, r);
        const long n_loose = counted_flight(engine, loose, r_loose);
        ASSERT_TRUE(r.ok() && r_loose.ok()) << file;
        EXPECT_GT(r.counters.steps, 2 * r_loose.counters.steps) << file;
        EXPECT_GT(r.counters.rhs_evaluations, r_loose.counters.rhs_evaluations * 5 / 4) << file;
        EXPECT_EQ(n, n_loose) << file << ": allocations grow with the steps";
        EXPECT_GT(n, 0) << file;  // the counter counts
    }
}
