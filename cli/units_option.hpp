// `--units si|imperial`, on every command that prints quantities: the unit
// system of the printed text (io/unit_system.hpp); unset, the input files'
// system decides (commands/output_units.hpp). JSON is SI whatever it says.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace stepsynth::cli {

struct UnitsFlag {
  std::string value;
  CLI::Option* option = nullptr;
  /// The value when given, else nullopt (the files decide).
  std::optional<std::string> Given() const {
    return option && option->count() > 0 ? std::optional<std::string>(value) : std::nullopt;
  }
};

inline void AddUnitsOption(CLI::App* sub, UnitsFlag& flag) {
  flag.option = sub->add_option("--units", flag.value,
                                "Print lengths and masses in si (mm, kg) or imperial (in, lb) units "
                                "(default: the system the input file is written in; JSON is SI always)")
                    ->check(CLI::IsMember({"si", "imperial"}))
                    ->type_name("si|imperial");
}

}  // namespace stepsynth::cli
