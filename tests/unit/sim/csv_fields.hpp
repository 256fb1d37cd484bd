// The comma-separated fields of one CSV line (the recordings' tests).
#pragma once

#include <sstream>
#include <string>
#include <vector>

inline std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string item;
  while (std::getline(s, item, ',')) out.push_back(item);
  return out;
}
