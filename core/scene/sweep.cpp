#include "core/scene/sweep.h"

#include <set>

#include "core/scene/scene_error.h"
#include "core/scene/scene_source.h"
#include "core/sim/seeded_draw.h"

namespace bubblesim {
namespace {

// Splits at commas that are outside brackets, braces and strings.
std::vector<std::string> splitTopLevel(const std::string& list, const std::string& where) {
  std::vector<std::string> parts;
  std::string current;
  int depth = 0;
  bool in_string = false, escaped = false;
  for (char c : list) {
    if (in_string) {
      current += c;
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == ',' && depth == 0) {
      parts.push_back(current);
      current.clear();
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') ++depth;
    if ((c == ']' || c == '}') && --depth < 0)
      throw SceneError(where, "unbalanced '" + std::string(1, c) + "' in the value list");
    current += c;
  }
  if (in_string) throw SceneError(where, "unterminated string in the value list");
  if (depth != 0) throw SceneError(where, "unclosed '[' or '{' in the value list");
  parts.push_back(current);
  return parts;
}

}  // namespace

Variation parseVariation(const std::string& argument) {
  const std::string where = "--vary " + argument;
  const auto eq = argument.find('=');
  if (eq == std::string::npos || argument.empty() || argument[0] != '/')
    throw SceneError(where, "expected /json/pointer=v1,v2,...");
  Variation v;
  v.pointer = argument.substr(0, eq);
  for (const std::string& text : splitTopLevel(argument.substr(eq + 1), where)) {
    if (text.empty())
      throw SceneError(where, "empty value in the list (values are separated by single commas)");
    try {
      v.values.push_back(parseOverrideValue(text, v.pointer));
    } catch (const SceneError& e) {  // e.g. a number too large for a double: its pointer, too
      throw SceneError(where, e.what());
    }
    v.texts.push_back(text);
  }
  return v;
}

Sweep::Sweep(std::vector<Variation> variations) : variations_(std::move(variations)) {
  std::set<std::string> seen;
  for (const Variation& v : variations_) {
    if (!seen.insert(v.pointer).second)
      throw SceneError("--vary " + v.pointer, "is given twice; list all its values in one --vary");
    if (v.values.empty()) throw SceneError("--vary " + v.pointer, "has no values");
    if (size_ > kMaxVariants / v.values.size())
      throw SceneError("--vary " + v.pointer, "the sweep would have more than " +
                                                  std::to_string(kMaxVariants) + " variants");
    size_ *= v.values.size();
  }
}

bool Sweep::variesSeed() const {
  for (const Variation& v : variations_)
    if (v.pointer == "/seed") return true;
  return false;
}

std::vector<std::size_t> Sweep::choices(std::size_t index) const {
  std::vector<std::size_t> out(variations_.size());
  for (std::size_t k = variations_.size(); k-- > 0;) {  // the last varies fastest
    out[k] = index % variations_[k].values.size();
    index /= variations_[k].values.size();
  }
  return out;
}

std::string Sweep::describe(std::size_t index) const {
  const std::vector<std::size_t> pick = choices(index);
  std::string text;
  for (std::size_t k = 0; k < variations_.size(); ++k)
    text += (k ? " " : "") + variations_[k].pointer + "=" + variations_[k].texts[pick[k]];
  return text;
}

nlohmann::json Sweep::variantDocument(const nlohmann::json& base, std::uint64_t base_seed,
                                      std::size_t index) const {
  nlohmann::json document = base;
  const std::vector<std::size_t> pick = choices(index);
  for (std::size_t k = 0; k < variations_.size(); ++k)
    setAtPointer(document, variations_[k].pointer, variations_[k].values[pick[k]]);
  if (!variesSeed()) setAtPointer(document, "/seed", variantSeed(base_seed, index));
  return document;
}

std::uint64_t variantSeed(std::uint64_t scene_seed, std::size_t index) {
  return splitMix64((scene_seed << 32) + static_cast<std::uint64_t>(index)) >> 34;
}

}  // namespace bubblesim
