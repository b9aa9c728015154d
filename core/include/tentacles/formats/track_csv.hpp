// TUMFTM race-track CSV files as closed roads.
#pragma once

#include <filesystem>

#include "tentacles/sim/world.hpp"

namespace tentacles {

// "# x_m,y_m,w_tr_right_m,w_tr_left_m" per line; a closing point equal to the first is dropped.
// Errors name the file and line.
Road read_track_csv(const std::filesystem::path& path);

}  // namespace tentacles
