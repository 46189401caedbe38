// \brief The command lines of the study tools (tools/study_*.cpp): `--name value` pairs and
// comma-separated lists of numbers.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace bubblesim::study {

// take(name, value) for each `--name value` pair in order; a name without a value goes to
// fail("missing value after --name"), which must not return.
template <class Take, class Fail>
void forEachOption(int argc, char** argv, Take&& take, Fail&& fail) {
  for (int i = 1; i < argc; i += 2) {
    const std::string name = argv[i];
    if (i + 1 >= argc) fail("missing value after " + name);
    take(name, std::string(argv[i + 1]));
  }
}

// "4,6,8" as numbers.
inline std::vector<double> numberList(const std::string& text) {
  std::vector<double> values;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) values.push_back(std::stod(item));
  return values;
}

}  // namespace bubblesim::study
