// Scene files (TOML, docs/scene-file.md) for fsi-step --scene-file: the scene's materials, boundary
// conditions, contact pairs, model choices and the displacement of one load step as fsi-step options.
// Read with toml11 (Debian libtoml11-dev, header-only); without it the build has no --scene-file
// (scene_files_supported() is false) and the scene reaches the tools through the pipelines'
// variables (scripts/scene_to_make.py). scripts/scene_to_make.py --check runs fsi-step --scene-file F --check.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "app/options.hpp"

namespace fracfsi {

bool scene_files_supported();

// (option name without "--", value) in the file's order; [load.displace] factors times `load`.
// InputError naming the file and key for a missing file, bad TOML or a value of the wrong type; the
// file is validated first against the one schema of scene files (docs/scene-file.md, "Checks"):
// unknown sections and keys (with the nearest known name), a missing [scene], values out of range.
std::vector<std::pair<std::string, std::string>> scene_fsi_step_options(const std::string& path, double load);

// argv with the scene's options first (fsi-step --scene-file FILE): options given on the command line win
// (a scalar option given there is not taken from the scene; repeatable ones, e.g. --displace, come
// after the scene's, so that the command line's win on shared nodes and names; --stokes replaces the
// scene's --flow, --rigid its --model-solid). Old option names count as their new ones (opts' aliases).
// The --scene-file FILE of a command line ("" when none).
std::string scene_file_argument(int argc, char** argv, const Options& opts);

std::vector<std::string> expand_scene_arguments(int argc, char** argv, const Options& opts);

}  // namespace fracfsi
