#include "core/scene/scene_source.h"

#include <cstdint>
#include <set>
#include <sstream>
#include <vector>

#include "core/io/regular_file.h"
#include "core/scene/scene.h"
#include "core/scene/scene_error.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;

// A scene of 2000 regions is a few hundred kilobytes; a file beyond this is not a scene.
constexpr std::uint64_t kLargestSceneFile = 64ull << 20;

std::string withoutExceptionPrefix(std::string what) {
  const auto close = what.find("] ");
  if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
    what = what.substr(close + 2);
  return what;
}

// JSON pointer of the element being parsed, kept by the parser callback below.
struct ParsePath {
  struct Level {
    bool array = false;
    long index = -1;
    std::string key;
    std::set<std::string> keys;
  };
  std::vector<Level> levels;

  std::string pointer() const {
    std::string p;
    for (const Level& l : levels) p += "/" + (l.array ? std::to_string(l.index) : l.key);
    return p;
  }
  void elementStarts() {
    if (!levels.empty() && levels.back().array) ++levels.back().index;
  }
  // The pointer of the value being read when the parser fails on it: in an array, the element
  // after the last one that parsed (the callback never saw it).
  std::string pointerOfFailingValue() const {
    ParsePath next = *this;
    next.elementStarts();
    return next.pointer();
  }
};

// Deeper documents are refused while parsing: copying, comparing, dumping a document and parsing
// nested shapes all recurse once per level, and a stack overflow is a crash, not a message
// (found with tools/fuzz.sh, docs/reliability.md). No scene needs more than a few dozen levels.
constexpr int kMaxNesting = 256;

void requireNesting(int depth, const std::string& where) {
  if (depth > kMaxNesting)
    throw SceneError(where, "nested deeper than " + std::to_string(kMaxNesting) +
                                " levels of arrays and objects; flatten the value");
}

// Parses with a callback that rejects duplicate keys (JSON allows them; nlohmann keeps the
// last silently, which would hide a user's mistake) and too deep nesting, and reports a number
// too large for a double at its own pointer. `where` turns a pointer inside the text into the
// place an error names. A syntax error is left to the caller (json::parse_error).
template <class Where>
json parseTracking(const std::string& text, const Where& where) {
  ParsePath path;
  auto callback = [&](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        path.elementStarts();
        requireNesting(depth, where(path.pointer()));
        path.levels.push_back({event == json::parse_event_t::array_start, -1, "", {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!path.levels.empty()) path.levels.pop_back();
        break;
      case json::parse_event_t::key: {
        ParsePath::Level& level = path.levels.back();
        level.key = parsed.get<std::string>();
        if (!level.keys.insert(level.key).second)
          throw SceneError(where(path.pointer()),
                           "duplicate key \"" + level.key + "\" (JSON would keep only the last)");
        break;
      }
      case json::parse_event_t::value:
        path.elementStarts();
        break;
    }
    return true;
  };
  try {
    return json::parse(text, callback);
  } catch (const json::out_of_range& e) {  // a number too large for a double
    throw SceneError(where(path.pointerOfFailingValue()), withoutExceptionPrefix(e.what()));
  }
}

json parseText(const std::string& text, const std::string& source) {
  try {
    return parseTracking(text, [&source](const std::string& pointer) {
      return pointer.empty() ? source : source + ": " + pointer;
    });
  } catch (const json::parse_error& e) {
    throw SceneError(source, withoutExceptionPrefix(e.what()));
  }
}

}  // namespace

json readSceneFile(const std::string& path) {
  std::string text;
  try {
    text = readRegularFile(path, kLargestSceneFile);
  } catch (const FileReadError& e) {
    switch (e.kind) {
      case FileKind::kMissing:
        throw InputError(path + ": no such scene file");
      case FileKind::kFolder:
        throw InputError(path + ": is a folder, not a scene file");
      case FileKind::kOther:
        throw InputError(path + ": " + e.what() + ", not a scene file");
      case FileKind::kRegular:
        break;
    }
    if (e.reason == FileReadError::Reason::kTooLarge)
      throw SceneError(path, e.what());  // too large to be a scene: exit 65, like bad JSON
    throw InputError(path + ": " + e.what());
  }
  return parseText(text, path);
}

json defaultSceneDocument() {
  return parseText(defaultSceneText(), "<embedded default scene>");
}

json parseSceneText(const std::string& text, const std::string& source) {
  return parseText(text, source);
}

json parseOverrideValue(const std::string& text, const std::string& pointer) {
  try {
    return parseTracking(text, [&pointer](const std::string& inside) { return pointer + inside; });
  } catch (const json::parse_error&) {
    return text;  // a bare word: a string
  }
}

void applyOverride(json& document, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || assignment.empty() || assignment[0] != '/')
    throw SceneError("--set " + assignment, "expected /json/pointer=value");
  const std::string pointer = assignment.substr(0, eq);
  setAtPointer(document, pointer, parseOverrideValue(assignment.substr(eq + 1), pointer));
}

void setAtPointer(json& document, const std::string& pointer, json value) {
  json::json_pointer target;
  try {
    target = json::json_pointer(pointer);
  } catch (const json::exception& e) {
    throw SceneError(pointer, std::string("not a valid JSON pointer (") + e.what() + ")");
  }
  if (target.empty()) throw SceneError(pointer, "cannot replace the whole scene");
  // Walk to the parent, creating optional objects that are missing (a misspelled key is then
  // caught by the parser as an unknown key); array elements must exist.
  const std::string key = target.back();
  std::vector<std::string> tokens;
  for (json::json_pointer p = target.parent_pointer(); !p.empty(); p = p.parent_pointer()) {
    tokens.insert(tokens.begin(), p.back());
    requireNesting(static_cast<int>(tokens.size()), pointer);
  }
  json* node = &document;
  std::string at;
  auto index = [&](const std::string& token, const json& array, bool allow_end) {
    std::size_t i = 0, used = 0;
    try {
      i = std::stoul(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || token.empty())
      throw SceneError(pointer, "array index \"" + token + "\" at " + (at.empty() ? "/" : at) +
                                    " is not a number");
    if (i > array.size() || (i == array.size() && !allow_end))
      throw SceneError(pointer, "array index " + token + " at " + (at.empty() ? "/" : at) +
                                    " is past the end (size " + std::to_string(array.size()) + ")");
    return i;
  };
  for (const std::string& token : tokens) {
    if (node->is_object()) {
      node = &(*node)[token];
      if (node->is_null()) *node = json::object();
    } else if (node->is_array()) {
      node = &(*node)[index(token, *node, false)];
    } else {
      throw SceneError(pointer, "cannot set: " + (at.empty() ? std::string("/") : at) +
                                    " is not an object or array");
    }
    at += "/" + token;
  }
  if (node->is_object()) {
    (*node)[key] = std::move(value);
  } else if (node->is_array()) {
    const std::size_t i = index(key, *node, true);
    if (i == node->size())
      node->push_back(std::move(value));
    else
      (*node)[i] = std::move(value);
  } else {
    throw SceneError(pointer, "cannot set: " + (at.empty() ? std::string("/") : at) +
                                  " is not an object or array");
  }
}

std::string sceneNameFromPath(const std::string& path) {
  std::string name = path;
  const auto slash = name.find_last_of('/');
  if (slash != std::string::npos) name = name.substr(slash + 1);
  const auto dot = name.rfind('.');
  if (dot != std::string::npos && dot > 0) name = name.substr(0, dot);
  std::string portable;
  for (char c : name) portable += isPortableChar(c) ? c : '_';
  return portable.empty() ? std::string("scene") : portable;
}

}  // namespace bubblesim
