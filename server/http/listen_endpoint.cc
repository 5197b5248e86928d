#include "server/http/listen_endpoint.h"

#include <stdexcept>

#include <boost/asio/ip/address.hpp>

namespace conav::http {

boost::asio::ip::tcp::endpoint listen_endpoint(const std::string& listen, const std::string& key) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos) throw std::runtime_error(key + " must be host:port");
  std::string host = listen.substr(0, colon);
  if (host == "localhost") host = "127.0.0.1";
  if (host.size() > 2 && host.front() == '[') host = host.substr(1, host.size() - 2);
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address(host, ec);
  if (ec) throw std::runtime_error(key + ": '" + host + "' is not an IP address");
  int port = 0;
  try {
    port = std::stoi(listen.substr(colon + 1));
  } catch (const std::exception&) {
    port = -1;
  }
  if (port < 0 || port > 65535) throw std::runtime_error(key + ": bad port in " + listen);
  return {address, static_cast<unsigned short>(port)};
}

}  // namespace conav::http
