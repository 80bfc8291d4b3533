// The monitor's HTTP endpoint (services/health_monitor/http_endpoint): a port in use is an
// error that names it, not a second listener that gets every other request (issue 9, defect 4:
// cpp-httplib's default SO_REUSEPORT let two monitors share 127.0.0.1:9464).
#include "http_endpoint.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace nadc::monitor {
namespace {

MonitorSnapshot empty() { return {}; }

TEST(HttpEndpoint, port_zero_picks_a_free_port) {
  HttpEndpoint first("127.0.0.1", 0, empty);
  EXPECT_GT(first.port(), 0);
}

TEST(HttpEndpoint, a_port_in_use_is_refused_with_its_number) {
  // GIVEN a monitor's endpoint on a free port
  HttpEndpoint first("127.0.0.1", 0, empty);
  const int port = first.port();
  // WHEN a second one binds the same port
  try {
    HttpEndpoint second("127.0.0.1", port, empty);
    FAIL() << "a second endpoint bound 127.0.0.1:" << port << " while the first listens";
  } catch (const std::runtime_error& e) {
    // THEN it throws, naming the address and the port
    const std::string message = e.what();
    EXPECT_NE(message.find("127.0.0.1:" + std::to_string(port)), std::string::npos) << message;
    EXPECT_NE(message.find("in use"), std::string::npos) << message;
  }
}

TEST(HttpEndpoint, the_port_is_free_again_once_the_endpoint_is_gone) {
  int port = 0;
  {
    HttpEndpoint first("127.0.0.1", 0, empty);
    port = first.port();
  }
  // SO_REUSEADDR is kept: a restarted monitor gets its port back at once
  HttpEndpoint again("127.0.0.1", port, empty);
  EXPECT_EQ(again.port(), port);
}

}  // namespace
}  // namespace nadc::monitor
