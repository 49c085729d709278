#pragma once
// Provenance recorded in every output (docs/file-formats.md): tool, version, git commit, scene name and
// SHA-256, seed, command line, and the parameters that shaped the result.
#include <string>

#include <nlohmann/json.hpp>

#include "core/scene.hpp"
#include "io/hdf5.hpp"

namespace dembreak {

struct Provenance {
  std::string tool;
  std::string command_line;
  nlohmann::json parameters = nlohmann::json::object();  // tool-specific knobs

  /// As a JSON object (for psd.json, master-curve.json).
  nlohmann::json to_json() const;
  /// As root attributes of an HDF5 output.
  void write(H5Writer& out) const;
};

/// The provenance of a tool run on a scene: scene name, file, SHA-256, overrides, seed, and the
/// resolved scene text as `parameters.scene`.
Provenance make_provenance(const std::string& tool, const std::string& command_line, const Scene* scene);

/// Copies the scene-provenance root attributes (scene, scene_name, scene_sha256, seed) of an
/// upstream file into a downstream output, so that every file names the scene it descends from.
void copy_scene_attributes(const H5Reader& in, H5Writer& out);

}  // namespace dembreak
