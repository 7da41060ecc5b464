#include "stillslam/viewer/viewer_server.hpp"

#include <pthread.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <functional>
#include <thread>

#include <fmt/format.h>
#include <httplib.h>

#include "stillslam/util/error.hpp"
#include "stillslam/viewer/three_js.hpp"
#include "stillslam/viewer/viewer_assets.hpp"

namespace stillslam {
namespace {

constexpr std::size_t kMaxRequestBody = 0;  // read-only: no request carries a body
// Threads beyond the event streams, so a page's plain requests never wait for a stream to end.
constexpr int kRequestThreads = 6;
constexpr auto kStreamPoll = std::chrono::milliseconds(500);
// httplib brotli-compresses, at brotli's highest quality, every response typed text/* or exactly
// application/json or application/javascript when the browser accepts br: with one page open on
// a real-time Bonn run that was 88 % of the viewer threads' CPU (perf), for bytes that only cross
// the loopback. A charset parameter keeps a type out of httplib's list, so the JSON and the
// scripts (three.js is 600 kB) go uncompressed; the page and its style are small.
constexpr const char* kJson = "application/json; charset=utf-8";
constexpr const char* kJavaScript = "application/javascript; charset=utf-8";

// Names the calling thread (at most 15 characters) so per-thread CPU time (top -H,
// /proc/PID/task/*/comm, bench/viewer_cost.py) tells the viewer's threads from tracking's.
void name_this_thread(const char* name) {
  pthread_setname_np(pthread_self(), name);
}

// httplib's thread pool with its threads named "viewer-http".
class NamedThreadPool final : public httplib::TaskQueue {
 public:
  explicit NamedThreadPool(std::size_t threads) : pool_(threads) {}
  void enqueue(std::function<void()> task) override {
    pool_.enqueue([task = std::move(task)] {
      name_this_thread("viewer-http");
      task();
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  httplib::ThreadPool pool_;
};

// "index" of the query: a frame number, or nullopt when absent; false when not a number.
bool frame_index(const httplib::Request& request, std::optional<std::size_t>& index) {
  if (!request.has_param("index")) {
    index.reset();
    return true;
  }
  const std::string text = request.get_param_value("index");
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) {
    return false;
  }
  index = value;
  return true;
}

void send_json(httplib::Response& response, const nlohmann::json& json) {
  response.set_header("Cache-Control", "no-store");
  response.set_content(json.dump(), kJson);
}

std::string event(const std::string& name, const nlohmann::json& data) {
  return fmt::format("event: {}\ndata: {}\n\n", name, data.dump());
}

}  // namespace

class ViewerServer::Impl {
 public:
  Impl(const ViewerContent& content, const ViewerAddress& address, const ViewerSettings& settings)
      : content_(content),
        host_(address.host),
        max_streams_(settings.max_clients),
        three_js_(read_three_js()) {
    const int threads = settings.max_clients + kRequestThreads;
    server_.new_task_queue = [threads] {
      return new NamedThreadPool(static_cast<std::size_t>(threads));
    };
    server_.set_payload_max_length(kMaxRequestBody);
    server_.set_read_timeout(5, 0);
    server_.set_write_timeout(5, 0);
    server_.set_keep_alive_max_count(20);
    server_.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                                 {"Content-Security-Policy",
                                  "default-src 'self'; img-src 'self' blob:; "
                                  "style-src 'self'; script-src 'self'"}});
    // Read-only: every method but GET (and HEAD, answered like GET) is refused here.
    server_.set_pre_routing_handler(
        [](const httplib::Request& request, httplib::Response& response) {
          if (request.method != "GET" && request.method != "HEAD") {
            response.status = 405;
            response.set_header("Allow", "GET, HEAD");
            response.set_content("method not allowed\n", "text/plain");
            return httplib::Server::HandlerResponse::Handled;
          }
          // httplib ignores a GET's body; a request that announces one is refused rather than
          // half-read.
          if (request.has_header("Transfer-Encoding") ||
              request.get_header_value<std::uint64_t>("Content-Length") > 0) {
            response.status = 413;
            response.set_content("requests carry no body here\n", "text/plain");
            return httplib::Server::HandlerResponse::Handled;
          }
          return httplib::Server::HandlerResponse::Unhandled;
        });
    server_.set_error_handler([](const httplib::Request&, httplib::Response& response) {
      if (response.body.empty()) {
        response.set_content(fmt::format("{}\n", response.status), "text/plain");
      }
    });
    // httplib's default also sets SO_REUSEPORT, which would let a second viewer share the
    // port (and the kernel split the pages between them): address reuse only.
    server_.set_socket_options([](socket_t socket) {
      const int yes = 1;
      setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    });
    add_routes();
    const int port = address.port == 0
                         ? server_.bind_to_any_port(host_)
                         : (server_.bind_to_port(host_, address.port) ? address.port : -1);
    if (port < 0) {
      throw Error(
          fmt::format("viewer: cannot listen on {}:{} (in use, or not an address of "
                      "this machine)",
                      host_, address.port));
    }
    port_ = port;
    thread_ = std::thread([this] {
      name_this_thread("viewer-accept");
      server_.listen_after_bind();
      listen_returned_ = true;
    });
    // httplib's stop() does nothing until the accept loop has begun, so a server destroyed at
    // once (a failed start, a test) would never stop: wait for the loop to run.
    while (!server_.is_running() && !listen_returned_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  ~Impl() {
    stopping_ = true;  // event streams end at their next poll
    server_.stop();
    thread_.join();
  }

  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] const std::string& host() const { return host_; }

 private:
  void add_asset(const std::string& route, std::string_view body, const char* type) {
    server_.Get(route, [body, type](const httplib::Request&, httplib::Response& response) {
      response.set_content(body.data(), body.size(), type);
    });
  }

  void add_routes() {
    add_asset("/", viewer_assets::index_html, "text/html; charset=utf-8");
    add_asset("/index.html", viewer_assets::index_html, "text/html; charset=utf-8");
    add_asset("/viewer.css", viewer_assets::viewer_css, "text/css");
    add_asset("/page_probe.js", viewer_assets::page_probe_js, kJavaScript);
    add_asset("/viewer.js", viewer_assets::viewer_js, kJavaScript);
    add_asset("/map_scene.js", viewer_assets::map_scene_js, kJavaScript);
    add_asset("/three.min.js", three_js_, kJavaScript);
    server_.Get("/api/info", [this](const httplib::Request&, httplib::Response& response) {
      send_json(response, content_.info());
    });
    server_.Get("/api/frames", [this](const httplib::Request&, httplib::Response& response) {
      send_json(response, content_.frames());
    });
    server_.Get("/api/map", [this](const httplib::Request&, httplib::Response& response) {
      send_json(response, content_.map());
    });
    server_.Get("/api/groundtruth", [this](const httplib::Request&, httplib::Response& response) {
      send_json(response, content_.ground_truth());
    });
    server_.Get("/api/frame", [this](const httplib::Request& request, httplib::Response& response) {
      std::optional<std::size_t> index;
      if (!frame_index(request, index)) {
        response.status = 400;
        response.set_content("index must be a frame number\n", "text/plain");
        return;
      }
      if (const auto frame = content_.frame(index)) {
        send_json(response, *frame);
      } else {
        response.status = 404;
        response.set_content("no such frame (yet)\n", "text/plain");
      }
    });
    server_.Get("/api/frame.jpg",
                [this](const httplib::Request& request, httplib::Response& response) {
                  std::optional<std::size_t> index;
                  if (!frame_index(request, index)) {
                    response.status = 400;
                    response.set_content("index must be a frame number\n", "text/plain");
                    return;
                  }
                  if (const auto jpeg = content_.frame_jpeg(index)) {
                    response.set_header("Cache-Control", "no-store");
                    response.set_content(*jpeg, "image/jpeg");
                  } else {
                    response.status = 404;
                    response.set_content("no frame image\n", "text/plain");
                  }
                });
    server_.Get("/api/events", [this](const httplib::Request&, httplib::Response& response) {
      stream_events(response);
    });
  }

  // One event per change: "frame" carries the frame's JSON, "map" only its version (the page
  // fetches /api/map, which may be large), "finished" once the run has ended.
  void stream_events(httplib::Response& response) {
    if (streams_.fetch_add(1) >= max_streams_) {
      streams_.fetch_sub(1);
      response.status = 503;
      response.set_header("Retry-After", "5");
      response.set_content("too many viewers\n", "text/plain");
      return;
    }
    response.set_header("Cache-Control", "no-store");
    auto seen = std::make_shared<SnapshotVersions>();
    response.set_chunked_content_provider(
        "text/event-stream",
        [this, seen](std::size_t /*offset*/, httplib::DataSink& sink) {
          if (stopping_) {
            sink.done();
            return true;
          }
          const SnapshotVersions now = content_.wait_for_change(*seen, kStreamPoll);
          std::string events;
          if (now.frame != seen->frame) {
            if (const auto frame = content_.frame(std::nullopt)) {
              events += event("frame", *frame);
            }
          }
          if (now.map != seen->map) {
            events += event("map", {{"version", now.map}});
          }
          if (now.finished && !seen->finished) {
            events += event("finished", nlohmann::json::object());
          }
          if (events.empty()) {
            events = ": keep-alive\n\n";  // lets a closed connection show up as a failed write
          }
          *seen = now;
          return sink.write(events.data(), events.size());
        },
        [this](bool) { streams_.fetch_sub(1); });
  }

  const ViewerContent& content_;
  std::string host_;
  int max_streams_;
  std::string three_js_;
  httplib::Server server_;
  std::atomic<int> streams_{0};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> listen_returned_{false};
  int port_ = 0;
  std::thread thread_;
};

ViewerServer::ViewerServer(const ViewerContent& content, const ViewerAddress& address,
                           const ViewerSettings& settings)
    : impl_(std::make_unique<Impl>(content, address, settings)) {}

ViewerServer::~ViewerServer() = default;

int ViewerServer::port() const {
  return impl_->port();
}

std::string ViewerServer::url() const {
  return fmt::format("http://{}:{}/", impl_->host(), impl_->port());
}

}  // namespace stillslam
