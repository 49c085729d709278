#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace dembreak {
/// Reads a JSON file; InputError naming the file when it is missing or malformed.
nlohmann::json read_json(const std::string& path);
/// Writes `j` (indented, trailing newline) to `path` atomically.
void write_json_atomic(const std::string& path, const nlohmann::json& j);
}  // namespace dembreak
