#include "nadc/mujoco/robot_mjcf.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "nadc/base/format_number.hpp"

namespace nadc::mujoco {

double physicsStep(double T_s, double longest_s) {
  // Equal steps so that an interval ends exactly at T (1e-9 absorbs T/h rounding), as
  // integrateInterval (core/robot/src/plant.cpp) does.
  const int n = std::max(1, static_cast<int>(std::ceil(T_s / longest_s - 1e-9)));
  return T_s / n;
}

namespace {

std::string num(double v) { return formatNumber(v); }

std::string vec(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

}  // namespace

std::string robotMjcf(const RobotParams& p, const PlantEngineConfig& plant, double torque_limit_Nm,
                      double timestep_s) {
  const double r = p.r_m, b = p.b_m;
  const double caster_r = r / 3.0;  // any radius: the ball only carries load
  const double wheel_half_width = std::min(0.25 * b, 0.04);
  const double reach = std::max({plant.caster_offset_m, p.d_m, r});
  std::ostringstream x;
  x << "<!-- nadc: the scenario's robot (plant_sim/mujoco/README.md). Open it with MuJoCo's\n"
       "     viewer (simulate robot.xml). P_o is the origin of body 'chassis' (axle midpoint,\n"
       "     x ahead, z up). The platform's viscous friction robot.friction_x/_y/_phi is not\n"
       "     in this file (a free joint has one damping for its 6 dofs): nadc sets it on the\n"
       "     chassis's free-joint dofs x, y and yaw after loading. -->\n";
  x << "<mujoco model=\"nadc_robot\">\n";
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  // Elliptic cones: the friction circle, not a pyramid, so slip starts where |f_t| = mu f_n.
  x << "  <option timestep=\"" << num(timestep_s)
    << "\" gravity=\"0 0 -9.81\" integrator=\"Euler\" cone=\"elliptic\"/>\n";
  x << "  <default>\n";
  x << "    <geom solref=\"" << num(plant.contact_time_constant_s) << " "
    << num(plant.contact_damping_ratio) << "\" contype=\"0\" conaffinity=\"0\"/>\n";
  x << "  </default>\n";
  x << "  <worldbody>\n";
  // Wheel contacts take the floor's friction (priority 1); casters their own (priority 2).
  x << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" conaffinity=\"1\" priority=\"1\""
    << " condim=\"3\" friction=\"" << num(plant.floor_friction) << " 0 0\""
    << " rgba=\"0.8 0.8 0.8 1\"/>\n";
  x << "    <body name=\"" << kChassisBody << "\" pos=\"" << vec(0, 0, r) << "\">\n";
  x << "      <freejoint name=\"root\"/>\n";
  // A flat platform: I_xx + I_yy = I_zz (perpendicular axes), split evenly.
  x << "      <inertial pos=\"" << vec(p.d_m, 0, 0) << "\" mass=\"" << num(p.m_c_kg)
    << "\" diaginertia=\"" << vec(p.I_c_kgm2 / 2, p.I_c_kgm2 / 2, p.I_c_kgm2) << "\"/>\n";
  x << "      <geom name=\"platform\" type=\"box\" pos=\"" << vec(reach / 2 - r / 2, 0, 0)
    << "\" size=\"" << vec(reach / 2 + r / 2, b - 2 * wheel_half_width, 0.02)
    << "\" rgba=\"0.2 0.4 0.8 1\"/>\n";
  const int casters = plant.casters == 2 ? 2 : 1;
  const bool frictionless = plant.caster_friction == 0.0;
  for (int i = 0; i < casters; ++i) {
    const double cx = i == 0 ? plant.caster_offset_m : -plant.caster_offset_m;
    x << "      <geom name=\"caster_" << (i == 0 ? "front" : "back") << "\" type=\"sphere\" size=\""
      << num(caster_r) << "\" pos=\"" << vec(cx, 0, caster_r - r)
      << "\" contype=\"1\" priority=\"2\" condim=\"" << (frictionless ? 1 : 3) << "\" friction=\""
      << num(plant.caster_friction) << " 0 0\" rgba=\"0.3 0.3 0.3 1\"/>\n";
  }
  for (int w = 0; w < 2; ++w) {
    const double y = w == 0 ? -b : b;  // right wheel on −y (x ahead, z up)
    const double damping = p.friction[3 + w];
    x << "      <body name=\"" << (w == 0 ? "right" : "left") << "_wheel\" pos=\"" << vec(0, y, 0)
      << "\">\n";
    // +y axis: a positive wheel velocity rolls P_o forward.
    x << "        <joint name=\"" << kWheelJoint[w] << "\" type=\"hinge\" axis=\"0 1 0\" damping=\""
      << num(damping) << "\"/>\n";
    x << "        <inertial pos=\"0 0 0\" mass=\"" << num(p.m_w_kg) << "\" diaginertia=\""
      << vec(p.I_m_kgm2, p.I_w_kgm2, p.I_m_kgm2) << "\"/>\n";
    // A ball touches the floor in one point under the wheel centre, at ±b as in (1)–(3);
    // the cylinder is what the viewer shows.
    x << "        <geom name=\"" << kWheelJoint[w] << "_contact\" type=\"sphere\" size=\"" << num(r)
      << "\" contype=\"1\" group=\"3\"/>\n";
    x << "        <geom name=\"" << kWheelJoint[w] << "_tyre\" type=\"cylinder\" size=\"" << num(r)
      << " " << num(wheel_half_width) << "\" zaxis=\"0 1 0\" rgba=\"0.1 0.1 0.1 1\"/>\n";
    x << "      </body>\n";
  }
  x << "    </body>\n";
  x << "  </worldbody>\n";
  x << "  <actuator>\n";
  for (int w = 0; w < 2; ++w)
    x << "    <motor name=\"" << kMotor[w] << "\" joint=\"" << kWheelJoint[w]
      << "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"" << num(-torque_limit_Nm) << " "
      << num(torque_limit_Nm) << "\"/>\n";
  x << "  </actuator>\n";
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace nadc::mujoco
