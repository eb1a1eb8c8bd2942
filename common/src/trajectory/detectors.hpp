// The event detectors of a flight (event_detector.hpp), one type per kind of event, and
// the set of them a flight carries: the flight-wide ones (crash, the 10 km, 14 km and
// Mach 1 prints, maximum q) and the thrust event's own (a guided cutoff, the burn's fuel
// depletion, VRCUT, the g-limit onset). Each keeps its own state: a one-shot detector
// disarms itself when it fires. Private to the engine.
#pragma once

#include <optional>
#include <vector>

#include "event_detector.hpp"
#include "target_cutoff.hpp"

namespace ragmop::detail {

class PropellantLedger;

// The altitude falls below the pad (1 m under the launch altitude): the flight ends.
class CrashDetector final : public EventDetector {
public:
    explicit CrashDetector(double launch_altitude_m) : launch_alt_(launch_altitude_m) {}
    double g(const Derived& d, const State&) const override { return d.altitude_m - (launch_alt_ - 1.0); }
    int direction() const override { return -1; }
    DetectorAction action() const override { return DetectorAction::Fail; }
    void occurred(FlightEvents& f) override;

private:
    double launch_alt_;
};

// A print caption the first time the altitude or the Mach number rises through a level
// (10 KMS, 14 KMS, MACH ONE).
class LevelPrint final : public EventDetector {
public:
    enum class Quantity { Altitude, Mach };
    LevelPrint(Quantity q, double level, EventKind caption) : quantity_(q), level_(level), caption_(caption) {}
    double g(const Derived& d, const State&) const override {
        if (!armed_) return 1.0;
        return (quantity_ == Quantity::Altitude ? d.altitude_m : d.mach) - level_;
    }
    int direction() const override { return +1; }
    DetectorAction action() const override { return DetectorAction::Continue; }
    void occurred(FlightEvents& f) override;
    bool armed() const override { return armed_; }

private:
    Quantity quantity_;
    double level_;
    EventKind caption_;
    bool armed_ = true;
};

// Maximum dynamic pressure (AQMAX): dq/dt falls through zero, once per flight, armed
// from the end of the vertical rise.
class MaxQDetector final : public EventDetector {
public:
    double g(const Derived& d, const State&) const override { return armed_ ? d.dq_dt : 1.0; }
    bool needs_forces() const override { return true; }
    int direction() const override { return -1; }
    DetectorAction action() const override { return DetectorAction::Continue; }
    void occurred(FlightEvents& f) override;
    bool armed() const override { return armed_; }
    void arm() { armed_ = true; }
    // A new thrust event can turn q over at its boundary (ATHREV): whether it did from
    // `before` to `after`, recorded as the maximum.
    bool turned_at_boundary(const Derived& before, const Derived& after, FlightEvents& f);

private:
    bool armed_ = false;
};

// The current burn's load is burned: the thrust event ends, and the burn's engines stay
// out after it (fired() until the next thrust event).
class FuelDepletion final : public EventDetector {
public:
    explicit FuelDepletion(const PropellantLedger& ledger) : ledger_(ledger) {}
    double g(const Derived& d, const State& y) const override;
    int direction() const override { return -1; }
    DetectorAction action() const override { return DetectorAction::EndThrustEvent; }
    void occurred(FlightEvents& f) override;
    bool armed() const override { return armed_; }
    void enter_event(bool armed) {
        armed_ = armed;
        fired_ = false;
    }
    bool fired() const { return fired_; }

private:
    const PropellantLedger& ledger_;
    bool armed_ = false;
    bool fired_ = false;
};

// VRCUT: the relative velocity reaches the cutoff and the thrust event ends (§2.3,
// Table 9-3 VSUBR trigger).
class RelativeVelocityCutoff final : public EventDetector {
public:
    explicit RelativeVelocityCutoff(double cutoff_m_s) : cutoff_(cutoff_m_s) {}
    double g(const Derived& d, const State&) const override { return d.v_rel_norm - cutoff_; }
    int direction() const override { return +1; }
    DetectorAction action() const override { return DetectorAction::EndThrustEvent; }

private:
    double cutoff_;
};

// The thrust acceleration rises through the g-limit: a discrete limit ends the thrust
// event, a continuous one throttles the liquid engines from here (a discontinuity).
class GLimitOnset final : public EventDetector {
public:
    GLimitOnset(double limit_g, GLimitMode mode) : limit_g_(limit_g), mode_(mode) {}
    double g(const Derived& d, const State&) const override { return armed_ ? d.thrust_accel_g - limit_g_ : 1.0; }
    bool needs_forces() const override { return true; }
    int direction() const override { return +1; }
    DetectorAction action() const override {
        return mode_ == GLimitMode::Discrete ? DetectorAction::EndThrustEvent : DetectorAction::Restart;
    }
    void occurred(FlightEvents& f) override;
    bool armed() const override { return armed_; }

private:
    double limit_g_;
    GLimitMode mode_;
    bool armed_ = true;
};

// Every detector of one flight.
class FlightDetectors {
public:
    FlightDetectors(double launch_altitude_m, const PropellantLedger& ledger);

    // Configures the detectors of thrust event ev; the fuel detector is armed when the
    // event's burn has a load left.
    void enter_event(const ThrustEventSettings& ev, const CaseSettings& cs, double mu_m3_s2, bool fuel_armed);

    // The segment's detectors, in the order their roots are handled.
    const std::vector<EventDetector*>& list() const { return list_; }

    MaxQDetector max_q;
    FuelDepletion fuel;
    std::optional<TargetCutoff> cutoff;  // the current event's guided cutoff

private:
    CrashDetector crash_;
    LevelPrint alt10_{LevelPrint::Quantity::Altitude, 10000.0, EventKind::Altitude10km};
    LevelPrint alt14_{LevelPrint::Quantity::Altitude, 14000.0, EventKind::Altitude14km};
    LevelPrint mach1_{LevelPrint::Quantity::Mach, 1.0, EventKind::MachOne};
    std::optional<RelativeVelocityCutoff> vrcut_;
    std::optional<GLimitOnset> g_limit_;
    std::vector<EventDetector*> list_;
};

}  // namespace ragmop::detail
