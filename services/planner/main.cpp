// nadc-planner: publishes the reference of one robot one step ahead.
#include "planner_app.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"nadc-planner: the trajectory planner (Reference one step ahead, PlanRequest)"};
  nadc::dds::ServiceOptions options;
  options.addTo(cli, /*with_robot_id=*/true, /*default_wait_readers=*/1);
  return nadc::dds::serviceMain(argc, argv, cli, options, "planner", [&] {
    return std::make_unique<nadc::planner::PlannerApp>(options);
  });
}
