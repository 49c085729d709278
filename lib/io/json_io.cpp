#include "io/json_io.hpp"

#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"

namespace dembreak {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::stringstream buf;
  buf << in.rdbuf();
  try {
    return nlohmann::json::parse(buf.str());
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

void write_json_atomic(const std::string& path, const nlohmann::json& j) {
  // NaN is not JSON: dump() writes null for it, which readers then reject by name.
  write_text_atomic(path, j.dump(2) + "\n");
}

}  // namespace dembreak
