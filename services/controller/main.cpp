// nadc-controller: the dynamic controller (32)/(34) as a DDS service, for every robot it sees.
#include "controller_app.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"nadc-controller: adaptive or non-adaptive dynamic controller (WheelTorque)"};
  nadc::dds::ServiceOptions options;
  options.addTo(cli, /*with_robot_id=*/false, /*default_wait_readers=*/0);
  std::string kind = "adaptive";
  cli.add_option("--controller", kind, "adaptive or nonadaptive")
      ->check(CLI::IsMember({"adaptive", "nonadaptive"}))
      ->capture_default_str();
  int torque_observers = 0;
  cli.add_option("--torque-observers", torque_observers,
                 "lockstep: WheelTorque readers besides the plants (recorders) to wait for")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  nadc::controller::CheckpointOptions checkpoints;
  cli.add_option("--checkpoint-dir", checkpoints.dir,
                 "estimator state per robot in DIR/robot_<id>.ckpt: resumed at start, "
                 "written every --checkpoint-period-s of sim time and on a clean stop");
  cli.add_option("--checkpoint-period-s", checkpoints.period_s,
                 "sim time between two checkpoints of a robot [s]")
      ->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  std::int32_t strength = nadc::controller::kPrimaryStrength;
  auto* strength_option =
      cli.add_option("--ownership-strength", strength,
                     "ownership strength of its WheelTorque writer: each robot applies the "
                     "commands of the strongest alive controller only")
          ->check(CLI::Range(0, 1000000))
          ->capture_default_str();
  bool standby = false;
  cli.add_flag("--standby", standby,
               "hot standby: ownership strength " +
                   std::to_string(nadc::controller::kStandbyStrength) +
                   "; it learns in shadow from the same states and takes a robot over when the "
                   "primary's commands miss the readers' deadline (killed, stopped, cut off)")
      ->excludes(strength_option);
  unsigned threads = 1;
  cli.add_option("--threads", threads,
                 "step the robots on K threads (each robot always on the same one, so every "
                 "result is the one thread's, bit for bit); torques are written by one")
      ->type_name("K")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  std::string shard_text;
  cli.add_option("--shard", shard_text,
                 "serve only shard I of N of the fleet: the robots with robot_id mod N = I "
                 "(the other shards' samples are filtered out by their writers)")
      ->type_name("I/N")
      ->check([](const std::string& text) {
        std::string why;
        return nadc::parseShard(text, why) ? std::string() : why;
      });
  return nadc::dds::serviceMain(argc, argv, cli, options, "controller", [&] {
    std::optional<nadc::Shard> shard;
    if (!shard_text.empty()) {
      std::string why;
      shard = nadc::parseShard(shard_text, why);
    }
    return std::make_unique<nadc::controller::ControllerApp>(
        options,
        kind == "adaptive" ? nadc::ControllerKind::kAdaptive : nadc::ControllerKind::kNonAdaptive,
        torque_observers, checkpoints, shard,
        standby ? nadc::controller::kStandbyStrength : strength, threads);
  });
}
