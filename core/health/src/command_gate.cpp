#include "nadc/health/command_gate.hpp"

#include <algorithm>
#include <cmath>

namespace nadc {

CommandGate::CommandGate(const CommandGateConfig& config) : config_(config) {}

void CommandGate::sampled(std::int64_t k, double t_s, std::int64_t token) {
  if (k < 0) return;
  samples_[static_cast<std::size_t>(k) % kRemembered] = Sample{k, t_s, token, token};
  newest_k_ = std::max(newest_k_, k);
}

void CommandGate::resent(std::int64_t k, std::int64_t token) {
  if (k < 0) return;
  Sample& s = samples_[static_cast<std::size_t>(k) % kRemembered];
  if (s.k == k) s.last_token = std::max(s.last_token, token);
}

const CommandGate::Sample* CommandGate::find(std::int64_t k) const {
  if (k < 0 || k > newest_k_) return nullptr;
  const Sample& s = samples_[static_cast<std::size_t>(k) % kRemembered];
  return s.k == k ? &s : nullptr;
}

bool CommandGate::answersSampled(const GateCommand& c) const {
  // A plant restarted at k = 0 sees its old k again: only the echoed token tells another
  // run's command from this one's.
  const Sample* s = find(c.k);
  return s && c.state_token >= s->first_token && c.state_token <= s->last_token;
}

bool CommandGate::answersNewest(const GateCommand& c) const {
  return c.k == newest_k_ && answersSampled(c);
}

GateOutput CommandGate::update(double t_s, const GateCommand* command,
                               const GateRequests& requests) {
  GateOutput out;
  // What this interval calls for on its own.
  GateLevel demanded = GateLevel::kNominal;
  const auto raise = [&](GateLevel to, std::uint32_t why) {
    out.reasons |= why;
    demanded = std::max(demanded, to);
  };
  if (requests.estop) raise(GateLevel::kEstop, kGateEstopRequest);
  if (!command) {
    raise(GateLevel::kStop, kGateCommandMissing);
  } else if (!std::isfinite(command->tau_Nm(0)) || !std::isfinite(command->tau_Nm(1))) {
    // A controller that outputs NaN or Inf is broken: its next command is no safer.
    raise(GateLevel::kEstop, kGateNonFinite);
  } else if (const Sample* s = answersSampled(*command) ? find(command->k) : nullptr; !s) {
    raise(GateLevel::kStop, kGateCommandBogus);
  } else {
    out.age_s = t_s - s->sampled_s;
    // Written so that a NaN age (or time) is stale; a negative one is a caller's clock error.
    if (!(out.age_s >= 0 && out.age_s <= config_.deadline_s))
      raise(GateLevel::kStop, kGateCommandStale);
  }
  if (!command || command->k != newest_k_) raise(GateLevel::kDegraded, kGateCommandLate);

  if (out.reasons & (kGateCommandMissing | kGateCommandStale | kGateCommandBogus))
    ++counters_.stale_intervals;
  if (out.reasons & kGateCommandLate) ++counters_.late_commands;
  if (out.reasons & kGateCommandBogus) ++counters_.bogus_commands;

  const auto enter = [&](GateLevel to, std::uint32_t why) {
    level_ = to;
    level_reasons_ = why;
    clear_ = false;
  };
  if (demanded > level_) {  // escalate at once
    if (demanded == GateLevel::kEstop) ++counters_.estops;
    ++counters_.escalations;
    enter(demanded, out.reasons);
  } else if (demanded == level_) {  // still called for: the hold starts again
    level_reasons_ |= out.reasons;
    clear_ = false;
  } else if (level_ == GateLevel::kEstop) {
    // Latched: only an explicit clear leaves it, to Stop (this interval still brakes).
    if (requests.clear_estop) {
      ++counters_.estop_clears;
      enter(GateLevel::kStop, out.reasons);
      clear_ = true;
      clear_since_s_ = t_s;
    }
  } else {
    // demanded < level: the level's conditions are clear; one level down after its hold.
    if (!clear_) {
      clear_ = true;
      clear_since_s_ = t_s;
    }
    const double hold_s = level_ == GateLevel::kStop ? config_.stop_hold_s : config_.clear_hold_s;
    if (t_s - clear_since_s_ >= hold_s) {
      enter(static_cast<GateLevel>(static_cast<int>(level_) - 1), out.reasons);
      // Stop → Degraded with an on-time command: Degraded's own hold starts now.
      if (demanded < level_) {
        clear_ = true;
        clear_since_s_ = t_s;
      }
    }
  }

  out.level = level_;
  out.applied = level_ <= GateLevel::kDegraded;
  if (out.applied) {
    out.tau_Nm = command->tau_Nm;  // exactly: lockstep runs stay bit-identical
  } else {
    ++counters_.braked_intervals;
  }
  return out;
}

const char* gateLevelName(GateLevel level) {
  switch (level) {
    case GateLevel::kNominal:
      return "nominal";
    case GateLevel::kDegraded:
      return "degraded";
    case GateLevel::kStop:
      return "stop";
    case GateLevel::kEstop:
      return "estop";
  }
  return "?";
}

}  // namespace nadc
