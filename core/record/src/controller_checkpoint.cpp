#include "nadc/record/controller_checkpoint.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>

#include "nadc/base/finite.hpp"
#include "nadc/base/format_number.hpp"
#include "nadc/record/crc32.hpp"

namespace nadc {
namespace {

// Layout, little-endian, version 2 (1 had no R):
//   header    magic "NADCCKPT", u32 version, u32 length (of the whole encoding)
//   identity  u32 robot_id, u8 kind, 3 zero bytes, u32 grid_per_axis, u32 centres, u32 weights,
//             f64 × 5 RBF grid, f64 T_s
//   k         i64
//   state     f64: ŵ, P (column-major), ŵ_good, i, NIS, trace(P), R (column-major), ν_{k−1},
//             φ(ν_{k−1}), p_{k−1},
//             ν^c_k, τ_{k−1}; u32 updates, gated, resets, consecutive_gated; u64 steps,
//             rejected; u8 has_history, 7 zero bytes
//   crc       u32 CRC-32 of every byte before it
constexpr std::array<std::uint8_t, 8> kMagic{'N', 'A', 'D', 'C', 'C', 'K', 'P', 'T'};
constexpr std::size_t kHeaderBytes = 16;
constexpr std::size_t kIdentityBytes = 5 * 4 + 6 * 8;
constexpr std::size_t kStateDoubles =
    kNumWeights * kNumWeights + 2 * kNumWeights + 2 + 2 + 4 + 2 + kNumCentres + 3 + 2 + 2;
constexpr std::size_t kCounterBytes = 4 * 4 + 2 * 8 + 8;
constexpr std::size_t kEncodedBytes =
    kHeaderBytes + kIdentityBytes + 8 + 8 * kStateDoubles + kCounterBytes + 4;

class ByteWriter {
 public:
  explicit ByteWriter(std::span<std::uint8_t> out) : out_(out) {}
  void bytes(std::span<const std::uint8_t> b) {
    std::memcpy(out_.data() + pos_, b.data(), b.size());
    pos_ += b.size();
  }
  void u8(std::uint8_t v) { out_[pos_++] = v; }
  void zeros(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) u8(0);
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  template <class Matrix>
  void doubles(const Matrix& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) f64(m.data()[i]);
  }
  std::size_t size() const { return pos_; }

 private:
  std::span<std::uint8_t> out_;
  std::size_t pos_{0};
};

// Reads within bounds the caller has checked (the whole length is known before any read).
class ByteReader {
 public:
  ByteReader(std::span<const std::uint8_t> in, std::size_t pos) : in_(in), pos_(pos) {}
  std::uint8_t u8() { return in_[pos_++]; }
  void skip(std::size_t n) { pos_ += n; }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(u8()) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  template <class Matrix>
  void doubles(Matrix& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = f64();
  }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t pos_;
};

void writeIdentity(ByteWriter& w, const CheckpointIdentity& id) {
  w.u32(id.robot_id);
  w.u8(static_cast<std::uint8_t>(id.kind));
  w.zeros(3);
  w.u32(id.grid_per_axis);
  w.u32(id.centres);
  w.u32(id.weights);
  for (const double v : {id.rbf.nu_r_min_radps, id.rbf.nu_r_max_radps, id.rbf.nu_l_min_radps,
                         id.rbf.nu_l_max_radps, id.rbf.variance, id.T_s})
    w.f64(v);
}

CheckpointIdentity readIdentity(ByteReader& r) {
  CheckpointIdentity id;
  id.robot_id = r.u32();
  id.kind = static_cast<ControllerKind>(r.u8());
  r.skip(3);
  id.grid_per_axis = r.u32();
  id.centres = r.u32();
  id.weights = r.u32();
  for (double* v : {&id.rbf.nu_r_min_radps, &id.rbf.nu_r_max_radps, &id.rbf.nu_l_min_radps,
                    &id.rbf.nu_l_max_radps, &id.rbf.variance, &id.T_s})
    *v = r.f64();
  return id;
}

void writeState(ByteWriter& w, const ControllerState& s) {
  const KalmanTunerState& kf = s.kalman;
  w.doubles(kf.w);
  w.doubles(kf.P);
  w.doubles(kf.w_good);
  w.doubles(kf.innovation);
  w.f64(kf.nis);
  w.f64(kf.trace);
  w.doubles(kf.R_Nm2);
  w.doubles(s.nu_prev);
  w.doubles(s.phi_prev);
  w.doubles(s.pose_prev);
  w.doubles(s.nu_c_now);
  w.doubles(s.last_tau_Nm);
  for (const std::uint32_t v : {kf.updates, kf.gated, kf.resets, kf.consecutive_gated}) w.u32(v);
  w.u64(s.steps);
  w.u64(s.rejected);
  w.u8(s.has_history ? 1 : 0);
  w.zeros(7);
}

void readState(ByteReader& r, ControllerState& s) {
  KalmanTunerState& kf = s.kalman;
  r.doubles(kf.w);
  r.doubles(kf.P);
  r.doubles(kf.w_good);
  r.doubles(kf.innovation);
  kf.nis = r.f64();
  kf.trace = r.f64();
  r.doubles(kf.R_Nm2);
  r.doubles(s.nu_prev);
  r.doubles(s.phi_prev);
  r.doubles(s.pose_prev);
  r.doubles(s.nu_c_now);
  r.doubles(s.last_tau_Nm);
  for (std::uint32_t* v : {&kf.updates, &kf.gated, &kf.resets, &kf.consecutive_gated}) *v = r.u32();
  s.steps = r.u64();
  s.rejected = r.u64();
  s.has_history = r.u8() != 0;
  r.skip(7);
}

bool stateIsFinite(const ControllerState& s) {
  const KalmanTunerState& kf = s.kalman;
  return isFinite(kf.w) && isFinite(kf.P) && isFinite(kf.w_good) && isFinite(kf.innovation) &&
         std::isfinite(kf.nis) && std::isfinite(kf.trace) && isFinite(kf.R_Nm2) &&
         isFinite(s.nu_prev) && isFinite(s.phi_prev) && isFinite(s.pose_prev) &&
         isFinite(s.nu_c_now) && isFinite(s.last_tau_Nm);
}

const char* kindName(ControllerKind kind) {
  return kind == ControllerKind::kAdaptive ? "adaptive" : "non-adaptive";
}

std::string shapeText(const CheckpointIdentity& id) {
  return std::to_string(id.grid_per_axis) + "×" + std::to_string(id.grid_per_axis) + " grid, " +
         std::to_string(id.centres) + " centres, " + std::to_string(id.weights) + " weights";
}

// The first setting that differs, as "key: checkpoint A, this controller B"; empty if none.
std::string scenarioDifference(const CheckpointIdentity& got, const CheckpointIdentity& want) {
  if (got.kind != want.kind)
    return std::string("controller: checkpoint ") + kindName(got.kind) + ", this controller " +
           kindName(want.kind);
  const struct {
    const char* key;
    double got, want;
  } numbers[] = {{"estimator.nu_r_min_radps", got.rbf.nu_r_min_radps, want.rbf.nu_r_min_radps},
                 {"estimator.nu_r_max_radps", got.rbf.nu_r_max_radps, want.rbf.nu_r_max_radps},
                 {"estimator.nu_l_min_radps", got.rbf.nu_l_min_radps, want.rbf.nu_l_min_radps},
                 {"estimator.nu_l_max_radps", got.rbf.nu_l_max_radps, want.rbf.nu_l_max_radps},
                 {"estimator.rbf_variance", got.rbf.variance, want.rbf.variance},
                 {"timing.T_s", got.T_s, want.T_s}};
  for (const auto& n : numbers) {
    // Bits, not values: the weights were learnt for exactly these centres.
    if (std::bit_cast<std::uint64_t>(n.got) != std::bit_cast<std::uint64_t>(n.want))
      return std::string(n.key) + ": checkpoint " + formatNumber(n.got) + ", this controller " +
             formatNumber(n.want);
  }
  return {};
}

CheckpointCheck refuse(CheckpointError error, std::string reason) {
  return {error, std::move(reason)};
}

}  // namespace

CheckpointIdentity checkpointIdentity(const ControllerConfig& config, std::uint32_t robot_id) {
  CheckpointIdentity id;
  id.robot_id = robot_id;
  id.kind = config.kind;
  id.rbf = config.rbf;
  id.T_s = config.T_s;
  return id;
}

void exportCheckpoint(const ControllerConfig& config, std::uint32_t robot_id, std::int64_t k,
                      const ControllerState& state, ControllerCheckpoint& out) {
  out.identity = checkpointIdentity(config, robot_id);
  out.k = k;
  out.state = state;
}

void importCheckpoint(const ControllerCheckpoint& checkpoint, std::int64_t next_k,
                      ControllerState& state) {
  state = checkpoint.state;
  if (next_k != checkpoint.k + 1) forgetHistory(state);
}

std::size_t checkpointBytes() { return kEncodedBytes; }

std::size_t encodeCheckpoint(const ControllerCheckpoint& c, std::span<std::uint8_t> out) {
  if (out.size() < kEncodedBytes) return 0;
  ByteWriter w(out);
  w.bytes(kMagic);
  w.u32(kCheckpointVersion);
  w.u32(static_cast<std::uint32_t>(kEncodedBytes));
  writeIdentity(w, c.identity);
  w.u64(static_cast<std::uint64_t>(c.k));
  writeState(w, c.state);
  w.u32(crc32(out.first(w.size())));
  return w.size();
}

CheckpointCheck decodeCheckpoint(std::span<const std::uint8_t> in,
                                 const CheckpointIdentity& expected, ControllerCheckpoint& out) {
  const std::string size = std::to_string(in.size()) + " bytes";
  if (in.size() < kHeaderBytes)
    return refuse(CheckpointError::kTruncated, "truncated: " + size + ", shorter than the " +
                                                   std::to_string(kHeaderBytes) + "-byte header");
  if (!std::equal(kMagic.begin(), kMagic.end(), in.begin()))
    return refuse(CheckpointError::kNotACheckpoint, "not a nadc checkpoint (no NADCCKPT magic)");
  ByteReader header(in, kMagic.size());
  const std::uint32_t version = header.u32();
  if (version != kCheckpointVersion)
    return refuse(CheckpointError::kUnsupportedVersion,
                  "unsupported version " + std::to_string(version) + " (this build reads " +
                      std::to_string(kCheckpointVersion) + ")");
  // Length and CRC first: they cover every byte without knowing the layout, so a corrupted
  // shape field reads as corruption, and only an intact file of another network as a shape.
  const std::uint32_t length = header.u32();
  if (length < kHeaderBytes + kIdentityBytes + 4 || in.size() < length)
    return refuse(CheckpointError::kTruncated,
                  "truncated: " + size + ", the header says " + std::to_string(length));
  if (in.size() > length)
    return refuse(CheckpointError::kTrailingBytes,
                  "trailing bytes: " + size + ", the header says " + std::to_string(length));
  ByteReader crc_reader(in, length - 4);
  const std::uint32_t stored_crc = crc_reader.u32();
  const std::uint32_t crc = crc32(in.first(length - 4));
  if (crc != stored_crc)
    return refuse(CheckpointError::kChecksumMismatch, "corrupted: CRC-32 " + std::to_string(crc) +
                                                          " of the content, " +
                                                          std::to_string(stored_crc) + " stored");

  ByteReader r(in, kHeaderBytes);
  const CheckpointIdentity id = readIdentity(r);
  if (id.grid_per_axis != expected.grid_per_axis || id.centres != expected.centres ||
      id.weights != expected.weights || length != kEncodedBytes)
    return refuse(CheckpointError::kWrongShape, "another network: checkpoint " + shapeText(id) +
                                                    ", this controller " + shapeText(expected));
  if (const std::string diff = scenarioDifference(id, expected); !diff.empty())
    return refuse(CheckpointError::kWrongScenario, "written for another scenario (" + diff + ")");
  if (id.robot_id != expected.robot_id)
    return refuse(CheckpointError::kWrongRobot, "written for robot " + std::to_string(id.robot_id) +
                                                    ", not robot " +
                                                    std::to_string(expected.robot_id));

  auto decoded = std::make_unique<ControllerCheckpoint>();  // ~80 kB: not on the stack
  decoded->identity = id;
  decoded->k = static_cast<std::int64_t>(r.u64());
  readState(r, decoded->state);
  if (!stateIsFinite(decoded->state))
    return refuse(CheckpointError::kNonFinite, "a non-finite value in the estimator state");
  out = *decoded;
  return {};
}

}  // namespace nadc
