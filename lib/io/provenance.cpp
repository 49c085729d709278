#include "io/provenance.hpp"

#include <chrono>
#include <ctime>

#include "dembreak/version.hpp"

namespace dembreak {
namespace {
std::string utc_now() {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
}  // namespace

Provenance make_provenance(const std::string& tool, const std::string& command_line, const Scene* scene) {
  Provenance p;
  p.tool = tool;
  p.command_line = command_line;
  if (scene) {
    p.parameters["scene_name"] = scene->name;
    p.parameters["scene_file"] = scene->source;
    p.parameters["scene_sha256"] = scene->sha256;
    p.parameters["scene_overrides"] = scene->overrides;
    p.parameters["seed"] = scene->assembly.seed;
    p.parameters["scene"] = scene->resolved.dump();
  }
  return p;
}

nlohmann::json Provenance::to_json() const {
  nlohmann::json j = parameters;
  j["tool"] = tool;
  j["version"] = version;
  j["git_commit"] = git_commit();
  j["command_line"] = command_line;
  j["created"] = utc_now();
  return j;
}

void Provenance::write(H5Writer& out) const {
  out.attr("tool", tool);
  out.attr("version", std::string(version));
  out.attr("git_commit", std::string(git_commit()));
  out.attr("command_line", command_line);
  out.attr("created", utc_now());
  for (auto it = parameters.begin(); it != parameters.end(); ++it) {
    const auto& v = it.value();
    if (v.is_string())
      out.attr(it.key(), v.get<std::string>());
    else if (v.is_number_integer())
      out.attr(it.key(), v.get<std::int64_t>());
    else if (v.is_number())
      out.attr(it.key(), v.get<double>());
    else if (v.is_boolean())
      out.attr(it.key(), static_cast<std::int64_t>(v.get<bool>()));
    else
      out.attr(it.key(), v.dump());
  }
}

void copy_scene_attributes(const H5Reader& in, H5Writer& out) {
  for (const char* name : {"scene", "scene_name", "scene_file", "scene_sha256"})
    if (auto s = in.attr_string(name)) out.attr(name, *s);
  if (auto seed = in.attr_int("seed")) out.attr("seed", *seed);
}

}  // namespace dembreak
