#pragma once
// Bytes to and from a local TCP port, for requests no well-behaved client would send (broken
// request lines, paths a client library would normalise, endless headers).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <string>

namespace stillslam::test {

class RawConnection {
 public:
  explicit RawConnection(int port) : socket_(::socket(AF_INET, SOCK_STREAM, 0)) {
    timeval timeout{10, 0};  // a safety net against a hung test, not a timed assertion
    setsockopt(socket_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(socket_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
  }
  ~RawConnection() { ::close(socket_); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  [[nodiscard]] bool connected() const { return connected_; }

  void send(const std::string& bytes) const {
    ::send(socket_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  }
  // Reads until the peer closes, `until` appears, or `limit` bytes came.
  [[nodiscard]] std::string receive(const std::string& until = {},
                                    std::size_t limit = 1 << 20) const {
    std::string received;
    char buffer[4096];
    while (received.size() < limit) {
      const ssize_t n = ::recv(socket_, buffer, sizeof(buffer), 0);
      if (n <= 0) {
        break;
      }
      received.append(buffer, static_cast<std::size_t>(n));
      if (!until.empty() && received.find(until) != std::string::npos) {
        break;
      }
    }
    return received;
  }

 private:
  int socket_;
  bool connected_ = false;
};

// The status code of a raw HTTP response ("HTTP/1.1 404 Not Found" -> 404), 0 when none came.
inline int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.", 0) != 0 || response.size() < 12) {
    return 0;
  }
  return std::stoi(response.substr(9, 3));
}

}  // namespace stillslam::test
