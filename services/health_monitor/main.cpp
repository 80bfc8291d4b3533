// nadc-monitor: watches the loop and publishes HealthStatus (minimal for now).
#include "monitor_app.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"nadc-monitor: health of every robot (HealthStatus)"};
  nadc::dds::ServiceOptions options;
  options.addTo(cli, /*with_robot_id=*/false, /*default_wait_readers=*/0);
  return nadc::dds::serviceMain(argc, argv, cli, options, "monitor", [&] {
    return std::make_unique<nadc::monitor::MonitorApp>(options);
  });
}
