// The viewer's server over a live content with one synthetic frame and map: every route, and
// what it refuses (paths outside its routes, writes, bodies, broken and oversized requests).
#include "stillslam/viewer/viewer_server.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "raw_http.hpp"
#include "stillslam/system/run_statistics.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/viewer/live_content.hpp"
#include "stillslam/viewer/three_js.hpp"

namespace stillslam {
namespace {

std::shared_ptr<FrameSnapshot> synthetic_frame() {
  auto frame = std::make_shared<FrameSnapshot>();
  FrameRecord record;
  record.index = 7;
  record.timestamp = 1.25;
  record.state = TrackingState::ok;
  record.features = 2;
  record.stage_times = {{"features", 3.0}, {"tracking", 2.0}};
  frame->record = frame_record_json(record);
  frame->pose = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1, 0.2, 0.3));
  frame->colour = cv::Mat(48, 64, CV_8UC3, cv::Scalar(40, 90, 160));
  KeypointRejection rejection;
  rejection.kept = {{10, 10}, {20, 30}};
  rejection.rejected = {{40, 20}};
  rejection.boxes = {cv::Rect2f(30, 10, 20, 25)};
  rejection.dynamic_mask = cv::Mat(48, 64, CV_8U, cv::Scalar(0));
  rejection.dynamic_mask(cv::Rect(30, 10, 20, 25)).setTo(255);
  frame->rejection = rejection;
  return frame;
}

std::shared_ptr<MapSnapshot> synthetic_map() {
  auto map = std::make_shared<MapSnapshot>();
  map->frame_index = 7;
  map->map.landmarks = {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(1, 0, 2),
                        Eigen::Vector3f(0, 1, 3)};
  map->map.keyframes = {{0, 1.0, SE3()}, {3, 1.2, SE3()}};
  map->map.covisibility = {{0, 3, 40}};
  map->trajectory = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.1f, 0, 0)};
  map->counters = {{"loops_closed", 0.0}};
  return map;
}

class ViewerServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(three_js_file())) {
      GTEST_SKIP() << three_js_file() << " is missing: install Debian's libjs-three";
    }
    board_.publish_frame(synthetic_frame());
    board_.publish_map(synthetic_map());
    Trajectory truth{{1.0, SE3()}, {1.2, SE3()}};
    content_ = std::make_unique<LiveContent>(board_, settings_, "synthetic",
                                             ground_truth_positions_json(truth, 1.0, SE3()));
    settings_.max_clients = 2;
    server_ = std::make_unique<ViewerServer>(*content_, ViewerAddress{"127.0.0.1", 0}, settings_);
  }

  [[nodiscard]] httplib::Client client() const {
    httplib::Client client("127.0.0.1", server_->port());
    client.set_read_timeout(10, 0);
    return client;
  }

  [[nodiscard]] std::string raw(const std::string& request) const {
    test::RawConnection connection(server_->port());
    EXPECT_TRUE(connection.connected());
    connection.send(request);
    return connection.receive();
  }

  // The status line and headers of the answer to `request`. The server answers a malformed
  // request at once but keeps the connection until its 5-s read timeout, so reading to the close
  // would wait that long for every refusal.
  [[nodiscard]] std::string raw_head(const std::string& request) const {
    test::RawConnection connection(server_->port());
    EXPECT_TRUE(connection.connected());
    connection.send(request);
    return connection.receive("\r\n\r\n");
  }

  SnapshotBoard board_;
  ViewerSettings settings_;
  std::unique_ptr<LiveContent> content_;
  std::unique_ptr<ViewerServer> server_;
};

TEST_F(ViewerServerTest, ServesThePageItsScriptsAndThreeJs) {
  auto http = client();
  for (const char* route : {"/", "/index.html", "/viewer.js", "/viewer.css", "/map_scene.js"}) {
    const auto response = http.Get(route);
    ASSERT_TRUE(response) << route;
    EXPECT_EQ(response->status, 200) << route;
    EXPECT_FALSE(response->body.empty()) << route;
  }
  EXPECT_NE(http.Get("/")->body.find("<script src=\"viewer.js\"></script>"), std::string::npos);
  EXPECT_EQ(http.Get("/viewer.js")->get_header_value("Content-Type"),
            "application/javascript; charset=utf-8");
  const auto three = http.Get("/three.min.js");
  ASSERT_TRUE(three);
  EXPECT_EQ(three->body.size(), std::filesystem::file_size(three_js_file()));
}

// A browser accepts brotli, which httplib would spend most of the viewer's CPU on for the map,
// the frames' JSON and three.js: they go uncompressed over the loopback.
TEST_F(ViewerServerTest, CompressesNeitherTheJsonNorTheScripts) {
  for (const char* route : {"/api/map", "/api/frame", "/three.min.js", "/viewer.js"}) {
    const std::string response =
        raw(std::string("GET ") + route +
            " HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept-Encoding: gzip, deflate, br\r\n"
            "Connection: close\r\n\r\n");
    EXPECT_NE(response.find("HTTP/1.1 200"), std::string::npos) << route;
    EXPECT_EQ(response.find("Content-Encoding"), std::string::npos) << route;
  }
}

TEST_F(ViewerServerTest, ServesTheSnapshotsAsJsonAndJpeg) {
  auto http = client();
  const auto info = nlohmann::json::parse(http.Get("/api/info")->body);
  EXPECT_EQ(info["mode"], "live");
  EXPECT_EQ(info["title"], "synthetic");

  const auto frame = nlohmann::json::parse(http.Get("/api/frame")->body);
  EXPECT_EQ(frame["index"], 7);
  EXPECT_EQ(frame["state"], "ok");
  EXPECT_EQ(frame["timings_ms"]["features"], 3.0);
  EXPECT_EQ(frame["pose"].size(), 7U);
  EXPECT_EQ(frame["boxes"].size(), 1U);

  const auto jpeg = http.Get("/api/frame.jpg");
  ASSERT_TRUE(jpeg);
  EXPECT_EQ(jpeg->get_header_value("Content-Type"), "image/jpeg");
  ASSERT_GT(jpeg->body.size(), 2U);
  EXPECT_EQ(static_cast<unsigned char>(jpeg->body[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(jpeg->body[1]), 0xD8);

  const auto map = nlohmann::json::parse(http.Get("/api/map")->body);
  EXPECT_EQ(map["landmarks"].size(), 3U);
  EXPECT_EQ(map["keyframes"].size(), 2U);
  EXPECT_EQ(map["covisibility"].size(), 1U);
  EXPECT_EQ(map["trajectory"].size(), 6U);

  EXPECT_EQ(nlohmann::json::parse(http.Get("/api/groundtruth")->body).size(), 6U);
  EXPECT_TRUE(nlohmann::json::parse(http.Get("/api/frames")->body).empty());
}

TEST_F(ViewerServerTest, StreamsFrameAndMapEventsAndTheEnd) {
  test::RawConnection stream(server_->port());
  ASSERT_TRUE(stream.connected());
  stream.send("GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n");
  std::string events = stream.receive("event: map");
  EXPECT_EQ(test::status_of(events), 200);
  EXPECT_NE(events.find("text/event-stream"), std::string::npos);
  EXPECT_NE(events.find("event: frame\ndata: {"), std::string::npos);
  board_.finish();
  events += stream.receive("event: finished");
  EXPECT_NE(events.find("event: finished"), std::string::npos);
}

TEST_F(ViewerServerTest, NoRequestPathReachesTheFileSystem) {
  for (const char* path :
       {"/../../../../etc/passwd", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
        "/..%2f..%2f..%2fetc%2fpasswd", "/etc/passwd", "//etc/passwd", "/api/../../etc/passwd",
        "/three.min.js/../../etc/passwd", "/usr/share/javascript/three/three.min.js",
        "/%2fetc%2fpasswd", "/api/frame.jpg/..", "/.%2e/.%2e/etc/passwd", "/viewer.js%00.html",
        "/api/map/../../../etc/shadow"}) {
    const std::string response = raw(std::string("GET ") + path +
                                     " HTTP/1.1\r\nHost: x\r\n"
                                     "Connection: close\r\n\r\n");
    const int status = test::status_of(response);
    EXPECT_TRUE(status == 404 || status == 400) << path << " answered " << status;
    EXPECT_EQ(response.find("root:"), std::string::npos) << path;
  }
  // An absolute URI in the request line names a path the same way: refused.
  const std::string absolute =
      raw("GET http://127.0.0.1/etc/passwd HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_NE(test::status_of(absolute), 200);
  EXPECT_EQ(absolute.find("root:"), std::string::npos);
}

TEST_F(ViewerServerTest, IsReadOnly) {
  auto http = client();
  EXPECT_EQ(http.Post("/", "x", "text/plain")->status, 405);
  EXPECT_EQ(http.Put("/api/map", "{}", "application/json")->status, 405);
  EXPECT_EQ(http.Delete("/api/frame")->status, 405);
  const std::string with_body = raw(
      "GET /api/map HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\nConnection: close\r\n\r\n" +
      std::string(1000, 'a'));
  EXPECT_EQ(test::status_of(with_body), 413);
}

TEST_F(ViewerServerTest, RefusesOversizedAndMalformedRequests) {
  const std::string long_uri = raw_head("GET /" + std::string(20000, 'a') +
                                        " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(test::status_of(long_uri), 414);
  const std::string long_header =
      raw_head("GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(20000, 'b') +
               "\r\nConnection: close\r\n\r\n");
  EXPECT_NE(test::status_of(long_header), 200);
  for (const std::string& garbage :
       {std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11),
        std::string("HELLO\r\n\r\n"), std::string("GET\r\n\r\n"),
        std::string("GET / HTTP/9.9\r\n\r\n")}) {
    EXPECT_NE(test::status_of(raw_head(garbage)), 200) << garbage;
  }
  // A header line without a colon is skipped by httplib's parser: the request is served.
  EXPECT_EQ(test::status_of(raw_head("GET /api/info HTTP/1.1\r\nHost x no colon\r\n"
                                     "Connection: close\r\n\r\n")),
            200);
  auto http = client();
  for (const char* bad : {"abc", "-1", "1e3", "99999999999999999999999", ""}) {
    EXPECT_EQ(http.Get((std::string("/api/frame?index=") + bad).c_str())->status, 400) << bad;
  }
  // Still serving after all that.
  EXPECT_EQ(http.Get("/api/info")->status, 200);
}

TEST_F(ViewerServerTest, ServesTenConcurrentClients) {
  std::vector<std::thread> clients;
  std::vector<int> served(10, 0);
  for (int c = 0; c < 10; ++c) {
    clients.emplace_back([this, c, &served] {
      auto http = client();
      for (int i = 0; i < 20; ++i) {
        const char* route = i % 2 == 0 ? "/api/map" : "/api/frame.jpg";
        if (const auto response = http.Get(route); response && response->status == 200) {
          ++served[static_cast<std::size_t>(c)];
        }
      }
    });
  }
  for (auto& thread : clients) {
    thread.join();
  }
  for (int c = 0; c < 10; ++c) {
    EXPECT_EQ(served[static_cast<std::size_t>(c)], 20) << "client " << c;
  }
}

TEST_F(ViewerServerTest, LimitsEventStreamsAndFreesTheirPlaces) {
  // max_clients = 2 (SetUp): a third stream is refused while two are open.
  auto open_stream = [this] {
    auto stream = std::make_unique<test::RawConnection>(server_->port());
    stream->send("GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n");
    EXPECT_EQ(test::status_of(stream->receive("event: frame")), 200);
    return stream;
  };
  auto first = open_stream();
  auto second = open_stream();
  EXPECT_EQ(
      test::status_of(raw("GET /api/events HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")),
      503);
  EXPECT_EQ(client().Get("/api/info")->status, 200);  // plain requests still served
  first.reset();
  // The closed stream's place comes free once its next write fails (a keep-alive every poll).
  int status = 503;
  for (int attempt = 0; attempt < 100 && status == 503; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    test::RawConnection third(server_->port());
    third.send("GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n");
    status = test::status_of(third.receive("\r\n\r\n"));
  }
  EXPECT_EQ(status, 200);
}

TEST_F(ViewerServerTest, StopsWithStreamsOpen) {
  test::RawConnection stream(server_->port());
  stream.send("GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(test::status_of(stream.receive("event: frame")), 200);
  server_.reset();  // returns: the stream ends at its next poll
  EXPECT_TRUE(server_ == nullptr);
}

TEST(ViewerServer, NamesTheAddressItCannotListenOn) {
  if (!std::filesystem::exists(three_js_file())) {
    GTEST_SKIP() << three_js_file() << " is missing: install Debian's libjs-three";
  }
  SnapshotBoard board;
  const LiveContent content(board, ViewerSettings{}, "x", nlohmann::json::array());
  const ViewerServer first(content, ViewerAddress{"127.0.0.1", 0}, ViewerSettings{});
  try {
    const ViewerServer second(content, ViewerAddress{"127.0.0.1", first.port()}, ViewerSettings{});
    FAIL() << "a second server bound the same port";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(std::to_string(first.port())), std::string::npos);
  }
}

}  // namespace
}  // namespace stillslam
