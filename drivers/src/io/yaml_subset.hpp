#pragma once
// The part of YAML our own files use (robot files, grid.yaml), read into a JSON value:
// block mappings by indentation (spaces only), block sequences ("- item"), flow sequences
// ("[1, 2, [3, 4]]"), plain, single- and double-quoted scalars, numbers, true/false, null and "#"
// comments. Anchors, tags, multi-line scalars and flow mappings are refused with the line.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace nbv::drivers {

/// Throws FileError naming `path` and the line for anything outside the subset, a duplicate
/// key or a bad indentation.
nlohmann::json parse_yaml_subset(const std::string& text, const std::filesystem::path& path);

}  // namespace nbv::drivers
