#pragma once
// The monitor's HTTP side (cpp-httplib): GET /healthz and GET /metrics, served from a thread of
// their own on HOST:PORT; the constructor binds or throws, the destructor stops and joins.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "monitor_view.hpp"

namespace httplib {
class Server;
}

namespace nadc::monitor {

/// "HOST:PORT" → host and port; throws std::invalid_argument naming the text when malformed.
void parseHostPort(const std::string& text, std::string& host, int& port);

class HttpEndpoint {
 public:
  HttpEndpoint(const std::string& host, int port, std::function<MonitorSnapshot()> snapshot);
  ~HttpEndpoint();
  HttpEndpoint(const HttpEndpoint&) = delete;
  HttpEndpoint& operator=(const HttpEndpoint&) = delete;
  int port() const { return port_; }

 private:
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::atomic<bool> listen_returned_{false};  ///< the listen loop has ended (or failed)
  int port_{0};
};

}  // namespace nadc::monitor
