// \brief Where a scene document comes from: a JSON file (syntax errors with line and column), the
// default scene embedded in the binary (configs/default.json), and `--set /pointer=value`
// overrides applied before parsing.
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace bubblesim {

// A scene file that is missing or unreadable (exit code 66).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json readSceneFile(const std::string& path);
// Scene JSON text -> document, as readSceneFile checks it (syntax errors with line and column,
// duplicate keys); `source` names the text in errors. Throws SceneError only.
nlohmann::json parseSceneText(const std::string& text, const std::string& source);
nlohmann::json defaultSceneDocument();
const char* defaultSceneText();  // configs/default.json, compiled in

// "/pointer=value": value is parsed as JSON, or taken as a string when it is not JSON.
// Throws SceneError naming the pointer when it cannot be applied.
void applyOverride(nlohmann::json& document, const std::string& assignment);
// The value half of an assignment (--set, --vary): JSON, or the text itself as a string.
nlohmann::json parseOverrideValue(const std::string& text, const std::string& pointer);
// document[pointer] = value, creating missing objects on the way (array elements must exist, or
// be the one just past the end). Throws SceneError naming the pointer.
void setAtPointer(nlohmann::json& document, const std::string& pointer, nlohmann::json value);

// "configs/rising.json" -> "rising".
std::string sceneNameFromPath(const std::string& path);

}  // namespace bubblesim
