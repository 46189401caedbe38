// \brief JSON -> Scene: every key typed and range-checked, unknown keys rejected with a
// did-you-mean, defaults filled in (Scene::resolved). Throws SceneError naming the JSON pointer.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/scene/scene.h"

namespace bubblesim {

// `name` is used when the document has no "name" key (the file stem, or "default").
Scene parseScene(nlohmann::json document, const std::string& name);

// Scene::hash of a resolved scene: 16 hex digits of FNV-1a over its dump (also of a
// scene.resolved.json read back).
std::string sceneHashOf(const nlohmann::json& resolved);

}  // namespace bubblesim
