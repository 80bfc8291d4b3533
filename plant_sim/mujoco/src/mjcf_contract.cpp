#include "nadc/mujoco/mjcf_contract.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <vector>

#include "nadc/base/format_number.hpp"
#include "nadc/mujoco/robot_mjcf.hpp"

namespace nadc::mujoco {

namespace {

bool finite(const mjtNum* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

/// "body 'name'" or "body #id". Built by appending: GCC 12 warns (-Wrestrict, bug 105329) on
/// "literal" + std::string.
std::string bodyName(const mjModel& m, int id) {
  const char* n = mj_id2name(&m, mjOBJ_BODY, id);
  std::string out = "body ";
  if (n) return out.append("'").append(n).append("'");
  return out.append("#").append(std::to_string(id));
}

}  // namespace

RobotIndices checkContract(const mjModel& m, double torque_limit_Nm, const std::string& source) {
  std::vector<std::string> why;
  RobotIndices ix;
  ix.chassis_body = mj_name2id(&m, mjOBJ_BODY, kChassisBody);
  if (ix.chassis_body < 0) {
    why.push_back(std::string("no body '") + kChassisBody + "' (its origin is P_o)");
  } else if (m.body_parentid[ix.chassis_body] != 0 || m.body_jntnum[ix.chassis_body] != 1 ||
             m.jnt_type[m.body_jntadr[ix.chassis_body]] != mjJNT_FREE) {
    why.push_back(std::string("body '") + kChassisBody +
                  "' must be a child of the world with one joint, a free joint");
  } else {
    const int j = m.body_jntadr[ix.chassis_body];
    ix.root_qpos = m.jnt_qposadr[j];
    ix.root_dof = m.jnt_dofadr[j];
  }
  for (int w = 0; w < 2; ++w) {
    const int j = mj_name2id(&m, mjOBJ_JOINT, kWheelJoint[w]);
    if (j < 0) {
      why.push_back(std::string("no wheel joint '") + kWheelJoint[w] + "'");
    } else if (m.jnt_type[j] != mjJNT_HINGE) {
      why.push_back(std::string("joint '") + kWheelJoint[w] + "' is not a hinge");
    } else if (ix.chassis_body >= 0 && m.body_parentid[m.jnt_bodyid[j]] != ix.chassis_body) {
      why.push_back(std::string("joint '") + kWheelJoint[w] + "' must move a child body of '" +
                    kChassisBody + "'");
    } else {
      ix.wheel_qpos[w] = m.jnt_qposadr[j];
      ix.wheel_dof[w] = m.jnt_dofadr[j];
    }
    const int a = mj_name2id(&m, mjOBJ_ACTUATOR, kMotor[w]);
    if (a < 0) {
      why.push_back(std::string("no actuator '") + kMotor[w] + "'");
      continue;
    }
    const std::string act = std::string("actuator '") + kMotor[w] + "'";
    if (m.actuator_trntype[a] != mjTRN_JOINT || j < 0 || m.actuator_trnid[2 * a] != j) {
      why.push_back(act + " must act on joint '" + kWheelJoint[w] + "'");
      continue;
    }
    // A motor: force = gear · gain · ctrl, no dynamics, no bias; gear · gain = 1 makes ctrl
    // the wheel torque in N m.
    const double scale = m.actuator_gear[6 * a] * m.actuator_gainprm[mjNGAIN * a];
    if (m.actuator_dyntype[a] != mjDYN_NONE || m.actuator_gaintype[a] != mjGAIN_FIXED ||
        m.actuator_biastype[a] != mjBIAS_NONE || scale != 1.0) {
      why.push_back(act + " must be a torque motor (<motor gear=\"1\">), ctrl = torque in N m");
      continue;
    }
    if (m.actuator_ctrllimited[a] && (m.actuator_ctrlrange[2 * a] > -torque_limit_Nm ||
                                      m.actuator_ctrlrange[2 * a + 1] < torque_limit_Nm)) {
      why.push_back(
          act + ": ctrlrange [" + formatNumber(m.actuator_ctrlrange[2 * a]) + ", " +
          formatNumber(m.actuator_ctrlrange[2 * a + 1]) +
          "] does not hold controller.torque_limit_Nm = " + formatNumber(torque_limit_Nm));
      continue;
    }
    ix.motor[w] = a;
  }
  for (int b = 1; b < m.nbody; ++b) {
    const bool moving = m.body_weldid[b] == b;  // the root of a rigid group moves on a joint
    if (!finite(m.body_mass + b, 1) || !finite(m.body_inertia + 3 * b, 3) ||
        !finite(m.body_ipos + 3 * b, 3)) {
      why.push_back(bodyName(m, b) + ": mass, inertia or centre of mass not finite");
    } else if (moving && m.body_subtreemass[b] <= 0.0) {
      why.push_back(bodyName(m, b) + ": moves but has no mass");
    }
  }
  if (!finite(m.dof_damping, m.nv)) why.push_back("a joint damping is not finite");
  if (why.empty()) return ix;
  std::string message = source + ": not a robot nadc can run (plant_sim/mujoco/README.md):";
  for (const std::string& w : why) message += "\n  " + w;
  throw MujocoModelError(message);
}

}  // namespace nadc::mujoco
