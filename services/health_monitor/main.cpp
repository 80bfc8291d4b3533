// nadc-monitor: the health of every robot and service (HealthStatus, /healthz, /metrics).
#include "monitor_app.hpp"

int main(int argc, char** argv) {
  CLI::App cli{
      "nadc-monitor: health of every robot and service (HealthStatus, /healthz, /metrics)"};
  nadc::monitor::MonitorOptions options;
  options.service.addTo(cli, /*with_robot_id=*/false, /*default_wait_readers=*/0);
  cli.add_option("--http", options.http,
                 "HTTP address of /healthz and /metrics, HOST:PORT (port 0: any), or off")
      ->capture_default_str();
  cli.add_option("--publish-period", options.publish_period_s,
                 "seconds between two HealthStatus publications of an unchanged state")
      ->check(CLI::Range(0.05, 3600.0))
      ->capture_default_str();
  cli.footer(
      "Thresholds are scenario keys health.* (see `nadc scenario --keys`).\n"
      "Example: nadc-monitor --domain 7 --http 127.0.0.1:9464 --set health.nis_rate_degraded=0.3\n"
      "         curl -s 127.0.0.1:9464/healthz");
  return nadc::dds::serviceMain(argc, argv, cli, options.service, "monitor", [&] {
    return std::make_unique<nadc::monitor::MonitorApp>(options);
  });
}
