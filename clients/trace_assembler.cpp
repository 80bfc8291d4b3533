#include "trace_assembler.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "nadc/common/trace_csv.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc::cli {

namespace {

using json = nlohmann::ordered_json;

double number(const json& j) { return j.is_number() ? j.get<double>() : NAN; }
double at(const json& a, std::size_t i) { return number(a.at(i)); }
Vec2 vec2(const json& a) { return Vec2{at(a, 0), at(a, 1)}; }

}  // namespace

TraceAssembler::TraceAssembler(std::string path, const RobotParams& nominal, long window_steps,
                               double hold_s, std::size_t max_held)
    : path_(std::move(path)),
      nominal_(nominal),
      window_(window_steps),
      hold_s_(hold_s),
      max_held_(max_held) {}

TraceAssembler::Step& TraceAssembler::step(long k, double received_s) {
  const auto [it, created] = steps_.try_emplace(k);
  if (created) it->second.first_seen_s = received_s;
  return it->second;
}

void TraceAssembler::add(const std::string& short_name, const json& j, double received_s) {
  if (!j.contains("k")) return;
  const long k = j["k"].get<long>();
  if (k <= written_k_) {  // its step is already written (or given up): too late
    if (short_name == "RobotState" || short_name == "Reference" || short_name == "WheelTorque") {
      ++incomplete_;
    }
    return;
  }
  if (short_name == "RobotState") {
    Step& s = step(k, received_s);
    s.t_s = number(j["t_s"]);
    for (int i = 0; i < 7; ++i) s.true_state(i) = at(j["true_state"], static_cast<std::size_t>(i));
    s.tau_applied_Nm = vec2(j["tau_applied_Nm"]);
    if (k > newest_state_k_) {
      newest_state_k_ = k;
    }
    writeUpTo(newest_state_k_ - window_, received_s);
  } else if (short_name == "Reference") {
    const json& now = j["ref_now"];
    ReferencePoint rp;
    rp.pose = Vec3{at(now["pose"], 0), at(now["pose"], 1), at(now["pose"], 2)};
    rp.v_mps = number(now["v_mps"]);
    rp.omega_radps = number(now["omega_radps"]);
    step(k, received_s).ref_now = rp;
  } else if (short_name == "WheelTorque") {
    Step& s = step(k, received_s);
    s.tau_Nm = vec2(j["tau_Nm"]);
    s.tau_cmd_Nm = vec2(j["tau_cmd_Nm"]);
  } else if (short_name == "EstimatorDiagnostics") {
    ControllerOutput out;
    out.innovation_Nm = vec2(j["innovation_Nm"]);
    out.nis = number(j["nis"]);
    out.p_diag_mean = number(j["p_diag_mean"]);
    out.p_trace = number(j["p_trace"]);
    out.G_hat(0, 0) = out.G_hat(1, 1) = number(j["g1"]);
    out.G_hat(0, 1) = out.G_hat(1, 0) = number(j["g2"]);
    out.nu_c_now = vec2(j["nu_c_now_radps"]);
    step(k, received_s).diagnostics = out;
  }
}

void TraceAssembler::finish() { writeUpTo(newest_state_k_ + 1, INFINITY); }

void TraceAssembler::writeUpTo(long k_last, double now_s) {
  while (!steps_.empty() && steps_.begin()->first <= k_last) {
    const auto it = steps_.begin();
    const bool waited = now_s - it->second.first_seen_s >= hold_s_;
    if (!it->second.whole() && !waited && steps_.size() <= max_held_) break;
    const auto next = steps_.find(it->first + 1);
    write(it->first, it->second, next == steps_.end() ? nullptr : &next->second);
    written_k_ = it->first;
    steps_.erase(it);
  }
}

void TraceAssembler::write(long k, const Step& s, const Step* next) {
  if (!s.t_s || !s.ref_now || !s.tau_Nm) {
    ++incomplete_;
    return;
  }
  ControllerOutput out = s.diagnostics.value_or(withoutDiagnostics());
  out.tau_Nm = *s.tau_Nm;
  out.tau_cmd_Nm = *s.tau_cmd_Nm;
  // The torque applied on [t_k, t_{k+1}) is what the plant reports at k+1.
  const Vec2 applied = next != nullptr && next->tau_applied_Nm ? *next->tau_applied_Nm : out.tau_Nm;
  TraceRow row = makeTraceRow(k, *s.t_s, s.true_state, *s.ref_now, out, applied, nominal_);
  row.v_r = s.ref_now->v_mps;
  row.omega_r = s.ref_now->omega_radps;
  if (!out_.is_open()) {
    out_.open(path_);
    if (!out_) throw std::runtime_error("cannot write " + path_);
    out_ << traceCsvHeader() << '\n';
    first_k_ = k;
  }
  out_ << traceCsvRow(row) << '\n';
  if (!out_) throw std::runtime_error("cannot write " + path_);
  last_k_ = k;
  ++rows_;
}

}  // namespace nadc::cli
