#include "http_endpoint.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <charconv>
#include <chrono>
#include <stdexcept>

namespace nadc::monitor {

void parseHostPort(const std::string& text, std::string& host, int& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw std::invalid_argument("--http: '" + text + "' is not HOST:PORT (e.g. 127.0.0.1:9464)");
  }
  host = text.substr(0, colon);
  const std::string p = text.substr(colon + 1);
  int value = -1;
  const auto [ptr, ec] = std::from_chars(p.data(), p.data() + p.size(), value);
  if (ec != std::errc() || ptr != p.data() + p.size() || value < 0 || value > 65535) {
    throw std::invalid_argument("--http: port '" + p + "' is not a number in [0, 65535]");
  }
  port = value;
}

HttpEndpoint::HttpEndpoint(const std::string& host, int port,
                           std::function<MonitorSnapshot()> snapshot)
    : server_(std::make_unique<httplib::Server>()) {
  server_->Get("/healthz", [snapshot](const httplib::Request&, httplib::Response& res) {
    const MonitorSnapshot s = snapshot();
    res.status = allOk(s) ? 200 : 503;
    res.set_content(healthJson(s), "application/json");
  });
  server_->Get("/metrics", [snapshot](const httplib::Request&, httplib::Response& res) {
    res.set_content(prometheusText(snapshot()), "text/plain; version=0.0.4; charset=utf-8");
  });
  server_->Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("nadc-monitor: GET /healthz, GET /metrics\n", "text/plain");
  });
  // cpp-httplib's default socket options add SO_REUSEPORT (0.11): a second server on the same
  // port then binds too and the kernel hands it every other connection. SO_REUSEADDR alone
  // still allows a restart while old connections are in TIME_WAIT, but not two listeners.
  server_->set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  if (port == 0) {
    port_ = server_->bind_to_any_port(host);
    if (port_ <= 0) throw std::runtime_error("cannot bind HTTP to " + host + " (any port)");
  } else {
    if (!server_->bind_to_port(host, port)) {
      throw std::runtime_error("cannot bind HTTP to " + host + ":" + std::to_string(port) +
                               ": port " + std::to_string(port) +
                               " is in use (another nadc-monitor? use --http HOST:0 for any "
                               "free port, or --http off) or not an address of this host");
    }
    port_ = port;
  }
  thread_ = std::thread([this] {
    server_->listen_after_bind();
    listen_returned_.store(true);
  });
}

HttpEndpoint::~HttpEndpoint() {
  // cpp-httplib's stop() does nothing until the listen loop runs (is_running()): an endpoint
  // destroyed right after it was made (a monitor failing at start-up, a test) would join a
  // thread that then listens forever. Wait for the loop to start (or to have ended) first.
  while (!server_->is_running() && !listen_returned_.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace nadc::monitor
