#include "app/report/udp_telemetry.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "app/report/json_writer.h"

namespace teleop::app {
namespace {

// the longest shortest-round-trip double: "-2.2250738585072014e-308" (17 digits, sign, point,
// exponent); to_chars picks fixed notation only when it is not longer
constexpr std::size_t kMaxNumberChars = 24;

constexpr const char* kUrlForm = "udp://A.B.C.D:PORT, e.g. udp://127.0.0.1:9870";

std::invalid_argument BadUrl(const std::string& url, const std::string& what) {
  return std::invalid_argument("telemetry URL '" + url + "': " + what + " (expected " + kUrlForm +
                               ")");
}

// parses "udp://A.B.C.D:PORT" into an IPv4 socket address, or throws BadUrl
sockaddr_in ParseUrl(const std::string& url) {
  const std::string scheme = "udp://";
  if (url.compare(0, scheme.size(), scheme) != 0) {
    const std::size_t end = url.find("://");
    throw BadUrl(url, end == std::string::npos ? "no scheme"
                                               : "scheme '" + url.substr(0, end) + "' is not udp");
  }
  const std::string rest = url.substr(scheme.size());
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos) throw BadUrl(url, "missing :PORT");
  const std::string host = rest.substr(0, colon);
  const std::string port = rest.substr(colon + 1);
  if (host.empty()) throw BadUrl(url, "missing host");

  sockaddr_in address{};
  address.sin_family = AF_INET;
  if (inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1) {
    throw BadUrl(url, "host '" + host + "' is not an IPv4 address literal");
  }
  if (port.empty()) throw BadUrl(url, "missing port");
  if (port.find_first_not_of("0123456789") != std::string::npos) {
    throw BadUrl(url, "port '" + port + "' is not a number");
  }
  // more than 5 digits is out of range whatever they are (and would overflow the parse)
  const long value = port.size() > 5 ? 0 : std::stol(port);
  if (value < 1 || value > 65535) throw BadUrl(url, "port " + port + " is outside 1-65535");
  address.sin_port = htons(static_cast<std::uint16_t>(value));
  return address;
}

// one node of the JSON object tree the column names describe
struct Node {
  std::string key;
  int column{-1};  // a leaf's row index; -1 for a group
  std::vector<Node> children;
};

Node* FindChild(Node* node, const std::string& key) {
  for (Node& child : node->children) {
    if (child.key == key) return &child;
  }
  return nullptr;
}

// adds column `index` under its '/'-separated name (`t` becomes "timestamp"); throws on an empty
// part, a duplicate, or a name that is both a value and a group
void Insert(const std::string& prefix, const std::string& name, int index, Node* root) {
  const std::string path = name == "t" ? "timestamp" : name;
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t slash = path.find('/', begin);
    parts.push_back(path.substr(begin, slash - begin));
    if (parts.back().empty()) {
      throw std::invalid_argument(prefix + "column '" + name +
                                  "' has an empty part (expected names like group/value)");
    }
    if (slash == std::string::npos) break;
    begin = slash + 1;
  }
  Node* node = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    Node* child = FindChild(node, parts[i]);
    if (child == nullptr) {
      node->children.push_back(Node{parts[i], -1, {}});
      child = &node->children.back();
    } else if (child->column >= 0) {
      throw std::invalid_argument(prefix + "column '" + name + "' puts a group where an earlier " +
                                  "column is a value (expected each name a value or a group)");
    }
    node = child;
  }
  if (FindChild(node, parts.back()) != nullptr) {
    throw std::invalid_argument(prefix + "column '" + name + "' clashes with an earlier column" +
                                (path != name ? " (t is sent as \"timestamp\")" : "") +
                                " (expected unique names, each a value or a group)");
  }
  node->children.push_back(Node{parts.back(), index, {}});
}

std::string Quoted(const std::string& key) {
  JsonWriter json;
  json.String(key);
  return json.str();
}

// writes `node` as an object into `literal`, marking where each number goes
void Emit(const Node& node, std::string* literal, std::vector<std::size_t>* fragment_end,
          std::vector<std::size_t>* order) {
  *literal += '{';
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    const Node& child = node.children[i];
    if (i) *literal += ',';
    *literal += Quoted(child.key);
    *literal += ':';
    if (child.column >= 0) {
      fragment_end->push_back(literal->size());
      order->push_back(static_cast<std::size_t>(child.column));
    } else {
      Emit(child, literal, fragment_end, order);
    }
  }
  *literal += '}';
}

// writes `value` at `p` (room for kMaxNumberChars); returns the end
char* PutNumber(double value, char* p) {
  if (std::isfinite(value)) {
    const std::to_chars_result r = std::to_chars(p, p + kMaxNumberChars, value);
    if (r.ec == std::errc()) return r.ptr;
  }
  std::memcpy(p, "null", 4);
  return p + 4;
}

}  // namespace

UdpTelemetry::UdpTelemetry(const std::string& url, std::vector<std::string> columns, int every_n)
    : url_(url), every_n_(every_n) {
  const sockaddr_in address = ParseUrl(url);
  const std::string prefix = "telemetry '" + url + "': ";
  if (every_n < 1) {
    throw std::invalid_argument(prefix + "every_n = " + std::to_string(every_n) +
                                " (expected >= 1)");
  }
  if (columns.empty()) throw std::invalid_argument(prefix + "no columns (expected at least one)");

  Node root;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    Insert(prefix, columns[i], static_cast<int>(i), &root);
  }
  Emit(root, &literal_, &fragment_end_, &order_);
  const std::size_t max_bytes = literal_.size() + order_.size() * kMaxNumberChars;
  if (max_bytes > kMaxDatagramBytes) {
    throw std::invalid_argument(prefix + std::to_string(columns.size()) +
                                " columns make datagrams of up to " + std::to_string(max_bytes) +
                                " bytes (expected at most " + std::to_string(kMaxDatagramBytes) +
                                ", the UDP limit)");
  }
  buffer_.resize(max_bytes);

  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), prefix + "socket");
  // connected: the kernel reports ICMP refusals on the next send, where they count as drops
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    const int error = errno;
    ::close(fd_);
    throw std::system_error(error, std::generic_category(), prefix + "connect");
  }
}

UdpTelemetry::~UdpTelemetry() { ::close(fd_); }

std::size_t UdpTelemetry::Format(const double* row) noexcept {
  char* p = buffer_.data();
  std::size_t begin = 0;
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const std::size_t end = fragment_end_[k];
    std::memcpy(p, literal_.data() + begin, end - begin);
    p += end - begin;
    begin = end;
    p = PutNumber(row[order_[k]], p);
  }
  std::memcpy(p, literal_.data() + begin, literal_.size() - begin);
  p += literal_.size() - begin;
  return static_cast<std::size_t>(p - buffer_.data());
}

void UdpTelemetry::Send(const double* row) noexcept {
  if (calls_++ % static_cast<std::uint64_t>(every_n_) != 0) return;
  const std::size_t n = Format(row);
  const ssize_t written = ::send(fd_, buffer_.data(), n, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (written == static_cast<ssize_t>(n)) {
    ++sent_;
  } else {
    ++dropped_;
    last_error_ = written < 0 ? errno : EMSGSIZE;
  }
}

}  // namespace teleop::app
