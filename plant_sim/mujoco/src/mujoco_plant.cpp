#include "nadc/mujoco/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "nadc/base/angle.hpp"

namespace nadc::mujoco {

namespace {

/// MuJoCo's warnings go to its own counters (d->warning), not to a MUJOCO_LOG.TXT in the
/// working directory (its default handler writes one).
void quietWarning(const char* /*message*/) {}

mjModel* load(const MjcfSource& source) {
  static bool installed = [] {
    mju_user_warning = quietWarning;
    return true;
  }();
  (void)installed;
  if (mj_version() != mjVERSION_HEADER)
    throw MujocoModelError("libmujoco " + std::to_string(mj_version()) +
                           " differs from the headers nadc was built with (" +
                           std::to_string(mjVERSION_HEADER) + ")");
  char error[1000] = "";
  mjModel* m = nullptr;
  if (!source.path.empty()) {
    m = mj_loadXML(source.path.c_str(), nullptr, error, sizeof error);
  } else {
    auto vfs = std::make_unique<mjVFS>();  // ~2 MB of file names: not on the stack
    mj_defaultVFS(vfs.get());
    const char* name = "robot.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(source.xml.size())) != 0)
      throw MujocoModelError(source.name() + ": cannot stage the MJCF for MuJoCo");
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], source.xml.data(),
                source.xml.size());
    m = mj_loadXML(name, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
  }
  if (!m) throw MujocoModelError(source.name() + ": MuJoCo cannot load it: " + error);
  return m;
}

Eigen::Quaterniond quatAt(const mjtNum* q) { return {q[0], q[1], q[2], q[3]}; }

double yawOf(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

}  // namespace

void MujocoPlant::ModelDeleter::operator()(mjModel* m) const { mj_deleteModel(m); }
void MujocoPlant::DataDeleter::operator()(mjData* d) const { mj_deleteData(d); }

// NOLINTNEXTLINE(modernize-pass-by-value): fixed-size Eigen vector, by reference
MujocoPlant::MujocoPlant(const MjcfSource& mjcf, const MujocoPlantOptions& options,
                         const PlantState& initial)
    : model_(load(mjcf)) {
  mjModel* m = model_.get();
  ix_ = checkContract(*m, options.torque_limit_Nm, mjcf.name());
  m->opt.timestep = options.timestep_s;
  if (options.platform_damping) {
    m->dof_damping[ix_.root_dof + 0] = (*options.platform_damping)[0];
    m->dof_damping[ix_.root_dof + 1] = (*options.platform_damping)[1];
    m->dof_damping[ix_.root_dof + 5] = (*options.platform_damping)[2];  // body z: yaw when level
  }
  data_.reset(mj_makeData(m));
  scratch_.reset(mj_makeData(m));
  mjData* d = data_.get();
  // Place P_o at the initial pose (height as in the model), let the contacts settle at rest,
  // then put the pose back exactly and start from rest: t = 0 is the scenario's state.
  const auto place = [&] {
    mjtNum* q = d->qpos + ix_.root_qpos;
    const Eigen::Quaterniond now = quatAt(q + 3);
    const Eigen::Quaterniond turn(
        Eigen::AngleAxisd(initial(2) - yawOf(now), Eigen::Vector3d::UnitZ()));
    const Eigen::Quaterniond q1 = (turn * now).normalized();
    q[0] = initial(0);
    q[1] = initial(1);
    q[3] = q1.w();
    q[4] = q1.x();
    q[5] = q1.y();
    q[6] = q1.z();
    for (int w = 0; w < 2; ++w) d->qpos[ix_.wheel_qpos[w]] = initial(3 + w);
    mju_zero(d->qvel, m->nv);
    mj_forward(m, d);
  };
  place();
  const long settle = std::lround(options.settle_s / options.timestep_s);
  for (long i = 0; i < settle; ++i) mj_step(m, d);
  place();
  d->time = 0;
  state_ = initial;
  state_.tail<2>() = Vec2::Zero();
  readState();
}

MujocoPlant::~MujocoPlant() = default;

void MujocoPlant::readState() {
  const mjData* d = data_.get();
  const mjtNum* q = d->qpos + ix_.root_qpos;
  bool finite = true;
  for (int i = 0; i < 7; ++i) finite = finite && std::isfinite(q[i]);
  // MuJoCo resets the data after a non-finite acceleration: the state is then lost, say so.
  const int bad = d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQVEL].number +
                  d->warning[mjWARN_BADQPOS].number;
  if (!finite || bad > 0) {
    state_.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  // φ continuous: the heading advances by the wrapped change of the yaw (|Δφ| ≪ π per T).
  const double yaw = yawOf(quatAt(q + 3));
  state_(2) += wrapAngle(yaw - state_(2));
  state_(0) = q[0];
  state_(1) = q[1];
  for (int w = 0; w < 2; ++w) {
    state_(3 + w) = d->qpos[ix_.wheel_qpos[w]];
    state_(5 + w) = d->qvel[ix_.wheel_dof[w]];
  }
}

void MujocoPlant::advance(const Vec2& tau_Nm, double T_s) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  d->ctrl[ix_.motor[0]] = tau_Nm(0);
  d->ctrl[ix_.motor[1]] = tau_Nm(1);
  const int n = std::max(1, static_cast<int>(std::lround(T_s / m->opt.timestep)));
  const int bad_before = d->warning[mjWARN_BADQACC].number;
  for (int i = 0; i < n; ++i) mj_step(m, d);
  if (d->warning[mjWARN_BADQACC].number != bad_before) ++bad_steps_;
  readState();
}

void MujocoPlant::apply(const DisturbanceEvent& event, const RobotParams& /*after*/) {
  if (event.kind == DisturbanceEvent::Kind::kPayload) {
    addPayload(event.payload);
  } else {
    model_->dof_damping[ix_.wheel_dof[event.fault.wheel == Wheel::kRight ? 0 : 1]] *=
        event.fault.factor;
  }
}

void MujocoPlant::addPayload(const Payload& payload) {
  mjModel* m = model_.get();
  const int b = ix_.chassis_body;
  const double m0 = m->body_mass[b], mp = payload.mass_kg;
  if (mp <= 0.0) return;
  const Eigen::Vector3d c0(m->body_ipos[3 * b], m->body_ipos[3 * b + 1], m->body_ipos[3 * b + 2]);
  // The point mass on the forward axis of P_o, at the height of the chassis's centre of mass
  // (a planar change, as in withPayload).
  const Eigen::Vector3d p(payload.offset_m, 0.0, c0.z());
  const double m1 = m0 + mp;
  const Eigen::Vector3d c1 = (m0 * c0 + mp * p) / m1;
  const Eigen::Matrix3d R = quatAt(m->body_iquat + 4 * b).toRotationMatrix();
  const Eigen::Vector3d I0(m->body_inertia[3 * b], m->body_inertia[3 * b + 1],
                           m->body_inertia[3 * b + 2]);
  // Parallel-axis theorem about the new centre: J(s) = m (|s|² E − s sᵀ).
  const auto shift = [](double mass, const Eigen::Vector3d& s) -> Eigen::Matrix3d {
    return mass * (s.squaredNorm() * Eigen::Matrix3d::Identity() - s * s.transpose());
  };
  const Eigen::Matrix3d J =
      R * I0.asDiagonal() * R.transpose() + shift(m0, c0 - c1) + shift(mp, p - c1);
  // MuJoCo keeps the principal moments and the rotation to the principal axes.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(J);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a rotation, not a reflection
  const Eigen::Quaterniond iq(axes);
  m->body_mass[b] = m1;
  for (int i = 0; i < 3; ++i) {
    m->body_ipos[3 * b + i] = c1(i);
    m->body_inertia[3 * b + i] = eig.eigenvalues()(i);
  }
  m->body_iquat[4 * b + 0] = iq.w();
  m->body_iquat[4 * b + 1] = iq.x();
  m->body_iquat[4 * b + 2] = iq.y();
  m->body_iquat[4 * b + 3] = iq.z();
  // The derived constants (subtree masses, inverse weights) for the new mass distribution.
  mj_setConst(m, scratch_.get());
}

}  // namespace nadc::mujoco
