#pragma once
// The viewer's web server (cpp-httplib) on its own thread pool: the page, three.js and the
// content's JSON/JPEG by fixed routes, updates as server-sent events. Read-only: GET and HEAD
// only, no request body, no route that reads a file named by the request. It starts listening
// in the constructor and stops, closing every stream, in the destructor.
#include <filesystem>
#include <memory>
#include <string>

#include "stillslam/viewer/viewer_content.hpp"
#include "stillslam/viewer/viewer_settings.hpp"

namespace stillslam {

struct ViewerAddress {
  std::string host = "127.0.0.1";  // loopback unless the user names another (--viewer-address)
  int port = 8765;                 // 0 = any free port (tests)
};

class ViewerServer {
 public:
  // Throws Error when three.js (three_js.hpp, read once here) is missing or the address cannot
  // be bound (naming both).
  ViewerServer(const ViewerContent& content, const ViewerAddress& address,
               const ViewerSettings& settings);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  [[nodiscard]] int port() const;
  [[nodiscard]] std::string url() const;  // http://HOST:PORT/

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stillslam
