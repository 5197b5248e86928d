#pragma once

#include <map>
#include <string>
#include <string_view>

namespace conav::http {

/// The operator page's files (server/http/www), by URL path ("/index.html", "/app.js",
/// "/app.css"), built into the program: it loads nothing from anywhere else.
const std::map<std::string, std::string_view>& page_assets();

}  // namespace conav::http
