// nadc-plant: the simulated robot as a DDS service.
#include "plant_app.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"nadc-plant: the simulated differential-drive robot (publishes RobotState)"};
  nadc::dds::ServiceOptions options;
  options.addTo(cli, /*with_robot_id=*/true, /*default_wait_readers=*/2);
  return nadc::dds::serviceMain(argc, argv, cli, options, "plant",
                                [&] { return std::make_unique<nadc::plant::PlantApp>(options); });
}
