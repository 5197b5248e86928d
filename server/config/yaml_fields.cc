#include "server/config/yaml_fields.h"

#include <fstream>
#include <sstream>

namespace conav::config::detail {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot be read (missing file or no permission)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace conav::config::detail
