#pragma once

#include <map>
#include <string>
#include <string_view>

namespace conav::clients::screen {

/// The pilot screen's files (clients/screen/www), by URL path ("/screen.html", ...), built
/// into the station: it loads nothing from anywhere else.
const std::map<std::string, std::string_view>& page_assets();

}  // namespace conav::clients::screen
