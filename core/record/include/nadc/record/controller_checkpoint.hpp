#pragma once
// A controller's per-robot state as a checkpoint, so that a restarted controller resumes where
// the last one stopped instead of relearning the robot: a plain struct (export/import) and its
// byte encoding. The encoding carries a magic, a version, its length, the network's shape and
// what gives the weights their meaning, and a CRC-32; decoding refuses, naming the reason, any
// input that is not exactly a checkpoint of this network, and never writes a half-loaded state.
// Doubles are stored as their IEEE-754 bits: a restored state is the exported one, bit for bit.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "nadc/control/dynamic_controller.hpp"

namespace nadc {

/// What a checkpoint must match to be loaded: the robot, the law, the network's shape and the
/// settings that give the weights their meaning.
struct CheckpointIdentity {
  std::uint32_t robot_id{0};
  ControllerKind kind{ControllerKind::kAdaptive};
  std::uint32_t grid_per_axis{kGridPerAxis};  ///< RBF centres per input axis
  std::uint32_t centres{kNumCentres};         ///< L
  std::uint32_t weights{kNumWeights};         ///< 2L + 2
  RbfGridConfig rbf{};  ///< centres m_i and R_f of (12): the meaning of ŵ1, ŵ2
  double T_s{0.05};     ///< [s] Ĝ = M̄ / T (9) and Δν scale with T
};

CheckpointIdentity checkpointIdentity(const ControllerConfig& config, std::uint32_t robot_id);

struct ControllerCheckpoint {
  CheckpointIdentity identity{};
  std::int64_t k{-1};       ///< the last step taken: `state` is the state after step k
  ControllerState state{};  ///< ŵ, P, counters and the previous sample's ν, φ, p, ν^c
};

/// The state after step k as a checkpoint (a copy: no allocation).
void exportCheckpoint(const ControllerConfig& config, std::uint32_t robot_id, std::int64_t k,
                      const ControllerState& state, ControllerCheckpoint& out);

/// The checkpoint's state, to answer step `next_k`. When next_k is not k + 1, samples were
/// missed and the stored ν_{k−1}, φ(ν_{k−1}) no longer precede the next sample: the history is
/// forgotten (forgetHistory), ŵ, P and the counters are kept.
void importCheckpoint(const ControllerCheckpoint& checkpoint, std::int64_t next_k,
                      ControllerState& state);

inline constexpr std::uint32_t kCheckpointVersion = 2;  ///< 2: R (adaptive R's estimate) added

/// Encoded size of a checkpoint of this build's network [bytes].
std::size_t checkpointBytes();

/// Encodes into `out`, which must hold checkpointBytes() bytes (preallocated by the caller:
/// no allocation here). Returns the bytes written, or 0 when `out` is too small.
std::size_t encodeCheckpoint(const ControllerCheckpoint& checkpoint, std::span<std::uint8_t> out);

enum class CheckpointError : std::uint8_t {
  kNone,
  kTruncated,           ///< fewer bytes than the header or the header's length
  kNotACheckpoint,      ///< wrong magic
  kUnsupportedVersion,  ///< a version this build does not read
  kTrailingBytes,       ///< more bytes than the header's length
  kChecksumMismatch,    ///< corrupted
  kWrongShape,          ///< another network size (centres, weights)
  kWrongScenario,       ///< same shape, but another law, RBF grid or sampling interval
  kWrongRobot,          ///< written for another robot
  kNonFinite,           ///< a NaN or Inf in the state (never written by a healthy controller)
};

struct CheckpointCheck {
  CheckpointError error{CheckpointError::kNone};
  std::string reason;  ///< empty when accepted; otherwise what is wrong, with the values

  bool ok() const { return error == CheckpointError::kNone; }
};

/// Decodes `in` and checks it against `expected`. `out` is written only when the whole
/// checkpoint is accepted.
CheckpointCheck decodeCheckpoint(std::span<const std::uint8_t> in,
                                 const CheckpointIdentity& expected, ControllerCheckpoint& out);

}  // namespace nadc
