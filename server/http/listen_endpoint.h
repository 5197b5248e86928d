#pragma once

#include <string>

#include <boost/asio/ip/tcp.hpp>

namespace conav::http {

/// The address a `*_listen` setting names: "host:port" with an IP address (IPv6 in
/// brackets) or localhost, port 0..65535 (0: any free port). `key` names the setting in
/// errors. @throws std::runtime_error naming the setting and what is wrong.
boost::asio::ip::tcp::endpoint listen_endpoint(const std::string& listen, const std::string& key);

}  // namespace conav::http
