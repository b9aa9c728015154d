// The controllers' tracking from an offset, at 3 to 15 m/s, on a line and a circle: the figures
// that show the default K and λ track well.
#pragma once

#include <filesystem>
#include <string>

namespace tentacles::studies {

// Writes DIR/tracking.json; returns a markdown table.
std::string run_tracking_study(const std::filesystem::path& dir);

}  // namespace tentacles::studies
