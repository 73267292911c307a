// Fields of one line of text, as the option values and the files of waypoints write them.
#pragma once

#include <string>
#include <vector>

namespace quadtune {

// `s` without the spaces, tabs and carriage returns around it.
std::string trim(const std::string& s);

// The fields of `s` between `separator`s, each trimmed; "" gives one empty field, "a," two.
std::vector<std::string> split_trimmed(const std::string& s, char separator);

}  // namespace quadtune
