#pragma once
// The command gate: every torque the plant applies goes through it. It owns the plant's
// command-staleness rule (a command is as old as the state it answers: its age runs from
// when that state was sampled) and a failsafe level per robot:
//
//   Nominal   the command answers the newest state and is within the deadline: applied as is
//   Degraded  applied, but it answers an older state (late), or the gate is recovering
//   Stop      no usable command (none, stale, bogus): zero torque (brake)
//   E-stop    latched: zero torque until an explicit clear request
//
// Escalation is immediate. Stop → Degraded once a usable command has been there for
// stop_hold_s (0: at the first one); Degraded → Nominal after clear_hold_s of commands that
// answer the newest state. An E-stop (an E-stop request, or a non-finite torque) is left only
// on a clear request, and only while nothing would trigger it again; it goes to Stop, never
// straight to driving. Time is an argument (the plant's clock: sim time in lockstep, the wall
// clock in realtime), so the gate is pure and deterministic: no allocation, no exceptions.
#include <array>
#include <cstdint>

#include "nadc/base/types.hpp"

namespace nadc {

enum class GateLevel : std::uint8_t { kNominal = 0, kDegraded = 1, kStop = 2, kEstop = 3 };

/// Bit flags naming what an update saw (GateOutput::reasons) or what put the gate at its level.
enum GateReason : std::uint32_t {
  kGateReasonNone = 0,
  kGateCommandMissing = 1u << 0,  ///< no command at all yet
  kGateCommandStale = 1u << 1,    ///< older than deadline_s (from the sampling of its state)
  kGateCommandBogus = 1u << 2,    ///< for a step not sampled (or forgotten), or another run
  kGateCommandLate = 1u << 3,     ///< usable, but answers an older state than the newest
  kGateNonFinite = 1u << 4,       ///< a non-finite torque (→ E-stop)
  kGateEstopRequest = 1u << 5,    ///< an explicit E-stop request (→ E-stop)
};

struct CommandGateConfig {
  // Defaults: the scenario schema (keys timing.deadline_s, gate.*; commandGateConfig()).
  double deadline_s{};    ///< [s] a command older than this is stale (timing.deadline_s)
  double stop_hold_s{};   ///< [s] usable commands this long before Stop → Degraded
  double clear_hold_s{};  ///< [s] on-time commands this long before Degraded → Nominal
};

/// A torque command as the gate sees it.
struct GateCommand {
  std::int64_t k{-1};           ///< step of the state it answers
  std::int64_t state_token{0};  ///< the stamp of the state it answers, echoed (see sampled())
  Vec2 tau_Nm{0, 0};            ///< [N m] (right, left) to apply on [t_k, t_{k+1})
};

struct GateRequests {
  bool estop{false};        ///< enter (or stay in) the E-stop
  bool clear_estop{false};  ///< leave the E-stop, if nothing triggers it
};

struct GateOutput {
  Vec2 tau_Nm{0, 0};  ///< [N m] to apply: the command's exactly, or zero when braking
  GateLevel level{GateLevel::kNominal};
  std::uint32_t reasons{kGateReasonNone};  ///< GateReason flags seen in this update
  bool applied{false};                     ///< tau_Nm is the command's
  double age_s{0};                         ///< [s] the command's age (when usable)
};

struct GateCounters {
  std::uint64_t stale_intervals{0};   ///< updates without a usable command (missing, stale, bogus)
  std::uint64_t late_commands{0};     ///< updates without the answer to the newest state
  std::uint64_t bogus_commands{0};    ///< updates whose command answered no state of this run
  std::uint64_t braked_intervals{0};  ///< updates that output zero torque (Stop, E-stop)
  std::uint64_t escalations{0};       ///< level raises
  std::uint64_t estops{0};            ///< E-stop entries
  std::uint64_t estop_clears{0};      ///< E-stops left on a clear request
};

class CommandGate {
 public:
  /// Steps remembered: a command for an older step is bogus.
  static constexpr std::size_t kRemembered = 256;

  explicit CommandGate(const CommandGateConfig& config);

  /// State k was sampled at `t_s` and sent with `token` (the plant: its steady clock at send,
  /// in ns; a command echoes it). Tokens of one run only increase.
  void sampled(std::int64_t k, double t_s, std::int64_t token);
  /// State k (the newest) was sent again with `token`: answers to any copy are its answers.
  void resent(std::int64_t k, std::int64_t token);
  /// True when `command` answers a state of this run that the gate still remembers.
  bool answersSampled(const GateCommand& command) const;
  /// True when `command` answers the newest state sampled.
  bool answersNewest(const GateCommand& command) const;

  /// One interval, at `t_s`, with the newest command (nullptr: none yet). Returns the torque
  /// to apply on it, the level and what was seen.
  GateOutput update(double t_s, const GateCommand* command, const GateRequests& requests = {});

  GateLevel level() const { return level_; }
  std::uint32_t levelReasons() const { return level_reasons_; }  ///< what raised the level
  const GateCounters& counters() const { return counters_; }
  const CommandGateConfig& config() const { return config_; }

 private:
  struct Sample {
    std::int64_t k{-1};  ///< -1: empty slot
    double sampled_s{0};
    std::int64_t first_token{0}, last_token{0};
  };
  const Sample* find(std::int64_t k) const;

  CommandGateConfig config_;
  std::array<Sample, kRemembered> samples_{};
  std::int64_t newest_k_{-1};
  GateLevel level_{GateLevel::kNominal};
  std::uint32_t level_reasons_{kGateReasonNone};
  bool clear_{false};        ///< the current level's conditions are clear…
  double clear_since_s_{0};  ///< [s] …since then
  GateCounters counters_;
};

const char* gateLevelName(GateLevel level);

}  // namespace nadc
