// SPDX-License-Identifier: BSD-3-Clause
/// @file settings_file.hpp
/// @brief `abcm track --config-file FILE`: track's options, the tracker's settings among them
/// (tracker_options.hpp), from an INI or TOML file (docs/user-guide.md "Settings files").
///
/// CLI11 reads config files on the main app only, so `--config-file` is declared there and
/// `abcm track` passes it up (CLI::App::fallthrough()). A key is an option of `abcm track`
/// without its dashes (`frames = 60`, `tracker-range = 0.03`, `no-noise = true`), outside any
/// section or in `[track]`; options on the command line win over the file. An unknown key or
/// another section is an error (exit 2), as is a bad value (named by its option).
#pragma once

#include <CLI/CLI.hpp>
#include <istream>
#include <memory>
#include <string>
#include <vector>

namespace abcm::cli {

/// @brief CLI11's INI/TOML reader with keys outside a section taken as `abcm track`'s and
/// every section but `[track]` refused.
class TrackSettingsFile : public CLI::ConfigINI {
 public:
  /// The items of the file, each under the `track` subcommand.
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    std::vector<CLI::ConfigItem> items = CLI::ConfigINI::from_config(input);
    for (CLI::ConfigItem& item : items) {
      if (item.parents.empty() && item.name != "++" && item.name != "--")
        item.parents = {"track"};
      else if (!item.parents.empty() && item.parents.front() != "track")
        throw CLI::ConfigError("settings file: a section [" + item.parents.front() +
                               "] (keys go outside any section or under [track])");
    }
    return items;
  }
};

/// @brief CLI11's message for a key that is no option ("INI was not able to parse track.x"),
/// said in the tool's words; other messages unchanged.
inline std::string settings_file_message(const std::string& what) {
  const std::string cli11 = "INI was not able to parse ";
  if (what.rfind(cli11, 0) != 0) return what;
  std::string key = what.substr(cli11.size());
  if (key.rfind("track.", 0) == 0) key = key.substr(6);
  return "settings file: unknown key '" + key + "' (abcm track has no option --" + key + ")";
}

/// @brief Declares `--config-file FILE` on the main app (read for `abcm track`).
inline void declare_settings_file(CLI::App& app) {
  app.config_formatter(std::make_shared<TrackSettingsFile>());
  app.set_config("--config-file", "",
                 "abcm track: read track's options (tracker settings too) from an INI or TOML "
                 "file; the command line wins");
  app.allow_config_extras(CLI::config_extras_mode::error);
}

}  // namespace abcm::cli
