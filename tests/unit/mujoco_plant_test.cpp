// The robot in MuJoCo (plant_sim/mujoco) against the analytic plant it must agree with where
// the analytic model's assumptions hold: no slip (high floor friction), no caster drag
// (frictionless casters), no pitching (a caster ahead and one behind).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "nadc/mujoco/plant_engine_factory.hpp"
#include "nadc/mujoco/robot_mjcf.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc {
namespace {

/// The paper robot on a floor where (2) holds: μ = 10 carries the saturated ±50 N m (333 N
/// at the rim against ~80 N of load per wheel), two casters keep the chassis level.
Scenario noSlipScenario() {
  Scenario s;
  s.deterministic = true;
  s.disturbances.payload_enabled = false;
  s.disturbances.fault_enabled = false;
  s.plant.floor_friction = 10.0;
  s.plant.caster_friction = 0.0;
  s.plant.casters = 2;
  return s;
}

RobotSimulator analyticRobot(const Scenario& s) {
  return RobotSimulator(simulatorConfig(s), initialPlantState(s, 1), noiseSeed(s, 1));
}

std::unique_ptr<mujoco::MujocoPlant> mujocoPlant(const Scenario& s) {
  return std::make_unique<mujoco::MujocoPlant>(mujoco::plantMjcf(s), mujoco::mujocoOptions(s),
                                               initialPlantState(s, 1));
}

/// MuJoCo's soft friction lets a contact that transmits a tangential force f creep at
/// v = R f / b (its steady state of a = a_ref − R f with a_ref = −b v): R = (1 − d)/d · w,
/// w the body's translational inverse weight, b = 2/(d tc) (MuJoCo's solref/solimp).
/// Returns v per newton [m/s/N] for the wheel contacts of this model.
double creepPerNewton(const mjModel& m) {
  const int wheel_geom = mj_name2id(&m, mjOBJ_GEOM, "wheel_right_contact");
  const double d = m.geom_solimp[5 * wheel_geom + 1];  // dmax: deep in the contact
  const double tc = m.geom_solref[2 * wheel_geom];
  const double w = m.body_invweight0[2 * m.geom_bodyid[wheel_geom]];
  return (1.0 - d) / d * w * d * tc / 2.0;
}

TEST(MujocoPlant, follows_the_analytic_plant_under_the_same_torques_for_20_s_open_loop) {
  // GIVEN the torque sequence of a 20 s closed-loop run on the analytic plant
  Scenario s = noSlipScenario();
  s.timing.duration_s = 20.0;
  const std::vector<TraceRow> recorded = simulate(s, ControllerKind::kNonAdaptive);
  s.plant.kind = PlantEngineKind::kMujoco;
  RobotSimulator analytic = analyticRobot(s);
  auto engine = mujocoPlant(s);
  const double creep = creepPerNewton(engine->model());
  const double h = engine->model().opt.timestep;
  RobotSimulator physics(simulatorConfig(s), std::move(engine), noiseSeed(s, 1));
  // WHEN both are driven open loop by it
  const double r = s.robot.r_m, b = s.robot.b_m, T = s.timing.T_s;
  double nu_error = 0, nu_bound = 0, pose_error = 0, pose_bound = 0, phi_error = 0, phi_bound = 0;
  double max_nudot = 0;
  std::vector<double> creep_nu;
  for (std::size_t k = 0; k + 1 < recorded.size(); ++k) {
    const Vec2 tau{recorded[k].tau_r, recorded[k].tau_l};
    const Vec2 nu_before = analytic.state().tail<2>();
    analytic.advance(tau);
    physics.advance(tau);
    const PlantState& a = analytic.state();
    const PlantState& m = physics.state();
    max_nudot = std::max(max_nudot, (a.tail<2>() - nu_before).cwiseAbs().maxCoeff() / T);
    // Creep of each wheel (its rim force is at most |τ|/r) and what it does to the pose by (4).
    const Vec2 slip = creep * tau.cwiseAbs() / r;  // [m/s] at the contacts
    phi_bound += T * (slip(0) + slip(1)) / (2 * b);
    pose_bound +=
        T * ((slip(0) + slip(1)) / 2 + std::abs(bodyVelocity(s.robot, a.tail<2>())(0)) * phi_bound);
    creep_nu.push_back(slip.maxCoeff() / r);
    nu_error = std::max(nu_error, (a.tail<2>() - m.tail<2>()).cwiseAbs().maxCoeff());
    pose_error = std::max(pose_error, (a.head<2>() - m.head<2>()).norm());
    phi_error = std::max(phi_error, std::abs(a(2) - m(2)));
  }
  // THEN the wheel velocities differ by no more than the creep plus the first-order (Euler)
  // integrator's lag of half a physics step behind RK4 (h/2 · max |ν̇|)
  nu_bound = *std::max_element(creep_nu.begin(), creep_nu.end()) + h / 2 * max_nudot;
  EXPECT_LT(nu_error, nu_bound) << "max |ν̇| " << max_nudot << " rad/s², creep " << creep;
  // AND the pose by no more than the creep integrated through the kinematics (4), plus the
  // integrator's half-step lag at the peak speed (1.2 m/s) and turn rate
  const double lag = h / 2 * (1.2 + 2.0 * 1.2);
  EXPECT_LT(phi_error, phi_bound + lag);
  EXPECT_LT(pose_error, pose_bound + lag);
  // AND the run went somewhere: metres travelled, not a robot at rest that "agrees"
  EXPECT_GT((analytic.state().head<2>() - initialPlantState(s, 1).head<2>()).norm(), 1.0);
  EXPECT_EQ(physics.state().allFinite(), true);
}

/// M̄ identified from two short torque steps from rest (one wheel each): over the first
/// interval M̄ (ν₁ − ν₀)/T = τ − F̄ ν̄ (7) with ν̄ the midpoint (V̄ ν̄ is second order at rest).
Mat2 identifyMass(const Scenario& s) {
  Mat2 accel, rhs;
  const Mat2 friction = RobotDynamics::from(s.robot).friction;
  for (int j = 0; j < 2; ++j) {
    RobotSimulator robot(simulatorConfig(s), mujocoPlant(s), 1);
    Vec2 tau = Vec2::Zero();
    tau(j) = 10.0;
    const Vec2 nu0 = robot.state().tail<2>();
    robot.advance(tau);
    const Vec2 nu1 = robot.state().tail<2>();
    accel.col(j) = (nu1 - nu0) / s.timing.T_s;
    rhs.col(j) = tau - friction * (nu0 + nu1) / 2.0;
  }
  return rhs * accel.inverse();
}

TEST(MujocoPlant, a_step_response_identifies_the_inertia_matrix_of_7_within_5_percent) {
  // GIVEN the MuJoCo robot sampled every 20 ms (four contact time constants)
  Scenario s = noSlipScenario();
  s.plant.kind = PlantEngineKind::kMujoco;
  s.timing.T_s = 0.02;
  // WHEN M̄ is identified from a torque step on each wheel
  const Mat2 identified = identifyMass(s);
  // THEN each entry is within 5 % of (7)
  const Mat2 expected = RobotDynamics::from(s.robot).mass;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(identified(i, j), expected(i, j), 0.05 * std::abs(expected(i, j)))
          << "M̄(" << i << "," << j << ")";
}

/// Wheel velocities after `seconds` of a constant torque from rest, with the scenario's
/// disturbances (scheduled at t = 0).
Vec2 stepResponse(const Scenario& s, const Vec2& tau, double seconds, bool in_mujoco) {
  RobotSimulator robot =
      in_mujoco ? RobotSimulator(simulatorConfig(s), mujocoPlant(s), 1) : analyticRobot(s);
  const long n = std::lround(seconds / s.timing.T_s);
  for (long k = 0; k < n; ++k) robot.advance(tau);
  return robot.state().tail<2>();
}

TEST(MujocoPlant, the_payload_and_the_friction_fault_change_it_as_the_analytic_model_predicts) {
  // GIVEN the robot, with the paper's payload, and with the paper's right-wheel fault
  Scenario nominal = noSlipScenario();
  nominal.plant.kind = PlantEngineKind::kMujoco;
  nominal.disturbances.payload_time_s = 0.0;
  nominal.disturbances.fault_time_s = 0.0;
  Scenario payload = nominal, fault = nominal;
  payload.disturbances.payload_enabled = true;
  fault.disturbances.fault_enabled = true;
  // WHEN each gets the same torque step: a forward push for 0.5 s (the payload's mass and
  // inertia show), a turn held for 3 s (the fault's friction shows near steady state)
  const Vec2 push{10.0, 10.0}, turn{8.0, 4.0};
  struct Case {
    const Scenario& scenario;
    Vec2 tau;
    double seconds;
  };
  for (const Case& c : {Case{payload, push, 0.5}, Case{fault, turn, 3.0}}) {
    const double seconds = c.seconds;
    const Vec2 a0 = stepResponse(nominal, c.tau, seconds, false);
    const Vec2 a1 = stepResponse(c.scenario, c.tau, seconds, false);
    const Vec2 m0 = stepResponse(nominal, c.tau, seconds, true);
    const Vec2 m1 = stepResponse(c.scenario, c.tau, seconds, true);
    // THEN MuJoCo's change has the analytic change's direction on each wheel, and its size
    // within 5 % (the plants themselves agree to well under that: the test above)
    for (int w = 0; w < 2; ++w) {
      const double predicted = a1(w) - a0(w), observed = m1(w) - m0(w);
      ASSERT_GT(std::abs(predicted), 0.05) << "the disturbance must show in the analytic plant";
      EXPECT_EQ(std::signbit(observed), std::signbit(predicted)) << "wheel " << w;
      EXPECT_NEAR(observed, predicted, 0.05 * std::abs(predicted)) << "wheel " << w;
    }
  }
}

TEST(MujocoPlant, same_scenario_same_bits) {
  // GIVEN two MuJoCo robots of one scenario WHEN driven alike THEN they agree bit for bit
  Scenario s = noSlipScenario();
  s.plant.kind = PlantEngineKind::kMujoco;
  s.timing.duration_s = 5.0;
  auto first = simulate(s, ControllerKind::kAdaptive, 1, mujoco::makePlantEngine);
  auto second = simulate(s, ControllerKind::kAdaptive, 1, mujoco::makePlantEngine);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    ASSERT_EQ(first[k].x, second[k].x) << k;
    ASSERT_EQ(first[k].nu_r, second[k].nu_r) << k;
    ASSERT_EQ(first[k].tau_l, second[k].tau_l) << k;
  }
}

/// The refusal of a user's MJCF (the generated robot with one change), or "" if it loads.
std::string refusal(const std::string& from, const std::string& to) {
  const Scenario s = noSlipScenario();
  const std::string xml = std::regex_replace(mujoco::plantMjcf(s).xml, std::regex(from), to);
  try {
    mujoco::MujocoPlant plant(mujoco::MjcfSource::text(xml), mujoco::mujocoOptions(s),
                              initialPlantState(s, 1));
  } catch (const mujoco::MujocoModelError& e) {
    return e.what();
  }
  return "";
}

TEST(MjcfContract, the_generated_robot_keeps_it) { EXPECT_EQ(refusal("$^", ""), ""); }

TEST(MjcfContract, a_model_without_a_wheel_joint_is_refused_naming_it) {
  const std::string why = refusal("\"wheel_left\"", "\"left_axle\"");
  EXPECT_NE(why.find("no wheel joint 'wheel_left'"), std::string::npos) << why;
}

TEST(MjcfContract, a_wrong_actuator_is_refused_with_the_reason) {
  const std::string gear = refusal("name=\"motor_right\" joint=\"wheel_right\" gear=\"1\"",
                                   "name=\"motor_right\" joint=\"wheel_right\" gear=\"2\"");
  const std::string servo =
      refusal("<motor name=\"motor_left\"", "<position kp=\"5\" name=\"motor_left\"");
  const std::string missing = refusal("name=\"motor_left\"", "name=\"drive_left\"");
  const std::string narrow = refusal("ctrlrange=\"-50 50\"", "ctrlrange=\"-20 20\"");
  EXPECT_NE(gear.find("actuator 'motor_right' must be a torque motor"), std::string::npos) << gear;
  EXPECT_NE(servo.find("actuator 'motor_left' must be a torque motor"), std::string::npos) << servo;
  EXPECT_NE(missing.find("no actuator 'motor_left'"), std::string::npos) << missing;
  EXPECT_NE(narrow.find("does not hold controller.torque_limit_Nm = 50"), std::string::npos)
      << narrow;
}

TEST(MjcfContract, nan_masses_are_refused_with_the_reason) {
  const std::string why = refusal("mass=\"30\"", "mass=\"nan\"");
  EXPECT_NE(why.find("the generated robot"), std::string::npos) << why;
  EXPECT_NE(why.find("mass"), std::string::npos) << why;
}

TEST(MjcfContract, a_chassis_without_a_free_joint_is_refused) {
  const std::string why = refusal("<freejoint name=\"root\"/>", "");
  EXPECT_NE(why.find("body 'chassis' must be a child of the world with one joint, a free joint"),
            std::string::npos)
      << why;
}

TEST(PlantEngineFactory, a_users_mjcf_file_is_run_and_a_missing_one_is_refused_naming_it) {
  // GIVEN the generated robot written to a file, named by plant.mjcf
  Scenario s = noSlipScenario();
  s.plant.kind = PlantEngineKind::kMujoco;
  const std::string dir = ::testing::TempDir() + "nadc_mjcf_" + std::to_string(::getpid());
  const std::string file = mujoco::writePlantModel(s, dir);
  s.plant.mjcf_path = file;
  // WHEN the factory makes the robot from it and drives it
  auto plant = mujoco::makePlantEngine(s, 1);
  plant->advance(Vec2{5.0, 5.0}, s.timing.T_s);
  // THEN it moved forward (positive wheel velocities roll P_o ahead)
  EXPECT_GT(plant->state()(5), 0.0);
  EXPECT_GT(plant->state()(6), 0.0);
  // AND writePlantModel copies the user's file
  EXPECT_EQ(mujoco::writePlantModel(s, dir + "/copy"), dir + "/copy/robot.xml");
  // AND a file that is not there is refused with its name
  s.plant.mjcf_path = dir + "/none.xml";
  try {
    mujoco::makePlantEngine(s, 1);
    FAIL() << "accepted";
  } catch (const mujoco::MujocoModelError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/none.xml"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(PlantEngineFactory, the_model_engine_is_the_analytic_plant_bit_for_bit) {
  // GIVEN the paper scenario WHEN run through the factory and through the core's default
  Scenario s;
  s.timing.duration_s = 3.0;
  const auto factory = simulate(s, ControllerKind::kAdaptive, 1, mujoco::makePlantEngine);
  const auto core = simulate(s, ControllerKind::kAdaptive);
  // THEN the rows are the same bits
  ASSERT_EQ(factory.size(), core.size());
  for (std::size_t k = 0; k < core.size(); ++k) ASSERT_EQ(factory[k].x, core[k].x) << k;
}

TEST(PlantEngineFactory, the_core_refuses_a_mujoco_scenario_it_cannot_run) {
  Scenario s;
  s.plant.kind = PlantEngineKind::kMujoco;
  EXPECT_THROW(simulate(s, ControllerKind::kAdaptive), std::invalid_argument);
}

TEST(PlantEngineFactory, a_contact_time_constant_under_two_physics_steps_is_refused) {
  Scenario s;
  s.plant.kind = PlantEngineKind::kMujoco;
  s.plant.contact_time_constant_s = 0.0015;
  try {
    mujoco::makePlantEngine(s, 1);
    FAIL() << "accepted";
  } catch (const mujoco::MujocoModelError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.contact_time_constant_s = 0.0015"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nadc
