#include "robust/phase_uncertainty.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace stepsynth::robust {
namespace {

/// The least duration, time-out and knot spacing a jitter leaves, s.
constexpr double kMinTime = 1e-6;

std::string Label(const std::string& phase, int index) {
  return index == 0 ? phase : fmt::format("{}.{}", phase, index);
}

const DrivePhase& PhaseOf(const Parameter& p, const Scenario& s) {
  if (p.phase < 0 || static_cast<std::size_t>(p.phase) >= s.drive_phases.size()) {
    throw std::invalid_argument(fmt::format("uncertainty: {} moves phase {}, the profile has {} phases", p.name,
                                            p.phase, s.drive_phases.size()));
  }
  return s.drive_phases[static_cast<std::size_t>(p.phase)];
}

const AccelerationProfile::Knot& KnotOf(const PhaseKnot& k, const Parameter& p, const Scenario& s) {
  if (k.phase < 0 || static_cast<std::size_t>(k.phase) >= s.drive_phases.size() ||
      static_cast<std::size_t>(k.knot) >= s.drive_phases[static_cast<std::size_t>(k.phase)].level.knots().size()) {
    throw std::invalid_argument(fmt::format(
        "uncertainty: {} moves knot {} of phase {}, which this profile does not have (the sample space was built "
        "for another phase structure)", p.name, k.knot, k.phase));
  }
  return s.drive_phases[static_cast<std::size_t>(k.phase)].level.knots()[static_cast<std::size_t>(k.knot)];
}

}  // namespace

std::vector<PhaseSlot> PhaseTimeSlots(const std::vector<DrivePhase>& phases, double knot_group_s) {
  std::vector<PhaseSlot> slots;
  for (int i = 0; i < static_cast<int>(phases.size()); ++i) {
    const DrivePhase& ph = phases[static_cast<std::size_t>(i)];
    const auto& knots = ph.level.knots();
    // Switches inside the level: a new group where the gap to the previous
    // knot exceeds knot_group; a group at t <= 0 is the phase's start. Named
    // NAME.g (always with its g, unlike the duration NAME).
    int group = -1;
    std::size_t current = 0;  // 1 + index in `slots` of the switch being collected; 0: none
    for (int k = 0; k < static_cast<int>(knots.size()); ++k) {
      if (k == 0 || knots[k].time_s - knots[k - 1].time_s > knot_group_s) {
        ++group;
        current = 0;
        if (knots[k].time_s > 0.0) {
          slots.push_back({fmt::format("{}.{}", ph.name, group), i, PhaseTime::kKnot, {}});
          current = slots.size();
        }
      }
      if (current > 0) slots[current - 1].knots.push_back({i, k});
    }
    if (ph.until && ph.until->kind == TriggerKind::kElapsed) slots.push_back({ph.name, i, PhaseTime::kElapsed, {}});
    if (ph.timeout_s < std::numeric_limits<double>::infinity())
      slots.push_back({ph.name + ".timeout", i, PhaseTime::kTimeout, {}});
  }
  return slots;
}

std::vector<PhaseSlot> PhaseLevelSlots(const std::vector<DrivePhase>& phases, bool skip_zero_levels) {
  std::vector<PhaseSlot> plateaus;
  bool have_previous = false;
  double previous = 0.0;
  for (int i = 0; i < static_cast<int>(phases.size()); ++i) {
    const DrivePhase& ph = phases[static_cast<std::size_t>(i)];
    int begun = 0;  // plateaus begun in this phase
    for (int k = 0; k < static_cast<int>(ph.level.knots().size()); ++k) {
      const double a = ph.level.knots()[static_cast<std::size_t>(k)].accel_mps2;
      if (!have_previous || a != previous) plateaus.push_back({Label(ph.name, begun++), i, PhaseTime::kNone, {}});
      plateaus.back().knots.push_back({i, k});
      have_previous = true;
      previous = a;
    }
  }
  if (skip_zero_levels) {
    std::erase_if(plateaus, [&](const PhaseSlot& s) {
      const PhaseKnot& k = s.knots.front();
      return phases[static_cast<std::size_t>(k.phase)].level.knots()[static_cast<std::size_t>(k.knot)].accel_mps2 == 0.0;
    });
  }
  return plateaus;
}

bool IsPhaseKnotParameter(const Parameter& p) {
  return (p.target == Target::kKnotTime || p.target == Target::kKnotLevel) &&
         (p.phase_time != PhaseTime::kNone || !p.phase_knots.empty());
}

double PhaseKnotNominal(const Parameter& p, const Scenario& s) {
  if (p.target == Target::kKnotLevel) return KnotOf(p.phase_knots.front(), p, s).accel_mps2;
  const DrivePhase& ph = PhaseOf(p, s);
  switch (p.phase_time) {
    case PhaseTime::kElapsed:
      if (!ph.until || ph.until->kind != TriggerKind::kElapsed)
        throw std::invalid_argument(fmt::format("uncertainty: {}: phase {} ends on no elapsed time", p.name, ph.name));
      return ph.until->threshold;
    case PhaseTime::kTimeout: return ph.timeout_s;
    case PhaseTime::kKnot: return KnotOf(p.phase_knots.front(), p, s).time_s;
    case PhaseTime::kNone: break;
  }
  throw std::invalid_argument(fmt::format("uncertainty: {} is not a phase parameter", p.name));
}

double KeepPhaseTimePhysical(const Parameter& p, double value) {
  const bool duration = p.phase_time == PhaseTime::kElapsed || p.phase_time == PhaseTime::kTimeout;
  return duration ? std::max(value, kMinTime) : value;
}

std::vector<AccelerationProfile::Knot>& PhaseKnotEdits::Level(const Scenario& out, int phase) {
  if (levels_.size() != out.drive_phases.size()) {
    levels_.assign(out.drive_phases.size(), {});
    touched_.assign(out.drive_phases.size(), false);
  }
  const auto i = static_cast<std::size_t>(phase);
  if (!touched_[i]) levels_[i] = out.drive_phases[i].level.knots(), touched_[i] = true;
  return levels_[i];
}

void PhaseKnotEdits::Apply(const Parameter& p, const Scenario& nominal, double value, Scenario& out) {
  if (p.target == Target::kKnotLevel) {
    for (const PhaseKnot& k : p.phase_knots) {
      KnotOf(k, p, nominal);  // checks the structure
      Level(out, k.phase)[static_cast<std::size_t>(k.knot)].accel_mps2 = value;
    }
    return;
  }
  const double shift = value - PhaseKnotNominal(p, nominal);
  DrivePhase& ph = out.drive_phases[static_cast<std::size_t>(p.phase)];
  switch (p.phase_time) {
    case PhaseTime::kElapsed: ph.until->threshold = value; break;
    case PhaseTime::kTimeout: ph.timeout_s = value; break;
    case PhaseTime::kKnot:
      for (const PhaseKnot& k : p.phase_knots) Level(out, k.phase)[static_cast<std::size_t>(k.knot)].time_s += shift;
      break;
    case PhaseTime::kNone: break;
  }
}

void PhaseKnotEdits::Finish(Scenario& out) {
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    if (!touched_[i]) continue;
    auto& knots = levels_[i];
    for (std::size_t k = 1; k < knots.size(); ++k) knots[k].time_s = std::max(knots[k].time_s, knots[k - 1].time_s + kMinTime);
    out.drive_phases[i].level = AccelerationProfile(std::move(knots));
    touched_[i] = false;
  }
}

}  // namespace stepsynth::robust
