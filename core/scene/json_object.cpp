#include "core/scene/json_object.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/scene/number_text.h"
#include "core/scene/scene_error.h"

namespace bubblesim {
namespace {

const char* typeName(const nlohmann::json& j) {
  if (j.is_number_integer() || j.is_number_unsigned()) return "an integer";
  if (j.is_number()) return "a number";
  return j.type_name();
}

std::string escapePointerToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

JsonObject::JsonObject(json& node, std::string pointer)
    : node_(&node), pointer_(std::move(pointer)) {
  if (!node.is_object())
    throw SceneError(pointer_.empty() ? "/" : pointer_,
                     std::string("must be an object, not ") + typeName(node));
}

std::string JsonObject::pointerOf(const std::string& key) const {
  return pointer_ + "/" + escapePointerToken(key);
}

bool JsonObject::has(const std::string& key) const {
  return node_->contains(key);
}

JsonObject::json& JsonObject::member(const std::string& key) {
  markKnown(key);
  auto it = node_->find(key);
  if (it == node_->end()) {
    std::vector<std::string> present;
    for (auto p = node_->begin(); p != node_->end(); ++p) present.push_back(p.key());
    const std::string near = didYouMean(key, present);
    throw SceneError(pointer_.empty() ? "/" : pointer_,
                     "missing required key \"" + key + "\"" +
                         (near.empty() ? "" : " (found \"" + near + "\": misspelled?)"));
  }
  return *it;
}

double JsonObject::number(const std::string& key) {
  const json& v = member(key);
  if (!v.is_number())
    throw SceneError(pointerOf(key), std::string("must be a number, not ") + typeName(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw SceneError(pointerOf(key), "must be finite");
  return d;
}

double JsonObject::number(const std::string& key, double fallback) {
  if (!has(key)) {
    markKnown(key);
    (*node_)[key] = fallback;
    return fallback;
  }
  return number(key);
}

int JsonObject::integer(const std::string& key) {
  const json& v = member(key);
  const bool integral = v.is_number_integer() || v.is_number_unsigned() ||
                        (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
  if (!integral)
    throw SceneError(pointerOf(key), std::string("must be an integer, not ") + typeName(v));
  const double d = v.get<double>();
  if (std::abs(d) > 2e9) throw SceneError(pointerOf(key), "is out of the integer range");
  return static_cast<int>(d);
}

int JsonObject::integer(const std::string& key, int fallback) {
  if (!has(key)) {
    markKnown(key);
    (*node_)[key] = fallback;
    return fallback;
  }
  return integer(key);
}

bool JsonObject::boolean(const std::string& key, bool fallback) {
  if (!has(key)) {
    markKnown(key);
    (*node_)[key] = fallback;
    return fallback;
  }
  const json& v = member(key);
  if (!v.is_boolean())
    throw SceneError(pointerOf(key), std::string("must be true or false, not ") + typeName(v));
  return v.get<bool>();
}

std::string JsonObject::string(const std::string& key) {
  const json& v = member(key);
  if (!v.is_string())
    throw SceneError(pointerOf(key), std::string("must be a string, not ") + typeName(v));
  return v.get<std::string>();
}

std::string JsonObject::string(const std::string& key, const std::string& fallback) {
  if (!has(key)) {
    markKnown(key);
    (*node_)[key] = fallback;
    return fallback;
  }
  return string(key);
}

std::string JsonObject::choice(const std::string& key, const std::vector<std::string>& options,
                               const std::string& fallback) {
  if (!has(key)) {
    markKnown(key);
    (*node_)[key] = fallback;
    return fallback;
  }
  return choice(key, options);
}

std::string JsonObject::choice(const std::string& key, const std::vector<std::string>& options) {
  const std::string value = string(key);
  if (std::find(options.begin(), options.end(), value) != options.end()) return value;
  std::ostringstream msg;
  msg << "unknown value \"" << value << "\"";
  const std::string suggestion = didYouMean(value, options);
  if (!suggestion.empty()) msg << " (did you mean \"" << suggestion << "\"?)";
  msg << "; expected one of:";
  for (const auto& o : options) msg << " \"" << o << "\"";
  throw SceneError(pointerOf(key), msg.str());
}

std::vector<double> JsonObject::numbers(const std::string& key, int count) {
  const json& v = member(key);
  const std::string where = pointerOf(key);
  if (!v.is_array() || static_cast<int>(v.size()) != count)
    throw SceneError(where, "must be an array of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number())
      throw SceneError(where + "/" + std::to_string(i),
                       std::string("must be a number, not ") + typeName(v[i]));
    out.push_back(v[i].get<double>());
    if (!std::isfinite(out.back()))
      throw SceneError(where + "/" + std::to_string(i), "must be finite");
  }
  return out;
}

std::vector<double> JsonObject::numbers(const std::string& key, int count,
                                        const std::vector<double>& fallback) {
  if (!has(key)) {
    markKnown(key);
    (*node_)[key] = fallback;
    return fallback;
  }
  return numbers(key, count);
}

double JsonObject::inRange(const Parameter& p, double value) const {
  checkRange(p, value, pointerOf(keyOf(p)));
  return value;
}

double JsonObject::number(const Parameter& p) {
  return p.has_default ? number(p, p.number) : inRange(p, number(keyOf(p)));
}

double JsonObject::number(const Parameter& p, double fallback) {
  return inRange(p, number(keyOf(p), fallback));
}

int JsonObject::integer(const Parameter& p) {
  return p.has_default ? integer(p, static_cast<int>(p.number))
                       : static_cast<int>(inRange(p, integer(keyOf(p))));
}

int JsonObject::integer(const Parameter& p, int fallback) {
  return static_cast<int>(inRange(p, integer(keyOf(p), fallback)));
}

bool JsonObject::boolean(const Parameter& p) {
  return boolean(keyOf(p), p.number != 0.0);
}

std::string JsonObject::string(const Parameter& p) {
  const std::string key = keyOf(p);
  if (p.options == nullptr) return p.has_default ? string(key, p.text) : string(key);
  return p.has_default ? choice(key, optionsOf(p), p.text) : choice(key, optionsOf(p));
}

JsonObject JsonObject::object(const std::string& key) {
  return JsonObject(member(key), pointerOf(key));
}

JsonObject JsonObject::optionalObject(const std::string& key) {
  if (!has(key)) (*node_)[key] = json::object();
  return object(key);
}

JsonObject::json& JsonObject::array(const std::string& key, bool required) {
  if (!required && !has(key)) (*node_)[key] = json::array();
  json& v = member(key);
  if (!v.is_array())
    throw SceneError(pointerOf(key), std::string("must be an array, not ") + typeName(v));
  return v;
}

JsonObject::json& JsonObject::raw(const std::string& key) {
  return member(key);
}

void JsonObject::rejectUnknownKeys() const {
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    if (known_.count(it.key())) continue;
    std::string msg = "unknown key \"" + it.key() + "\"";
    const std::string suggestion =
        didYouMean(it.key(), std::vector<std::string>(known_.begin(), known_.end()));
    if (!suggestion.empty()) msg += " (did you mean \"" + suggestion + "\"?)";
    msg += "; known keys here:";
    for (const auto& k : known_) msg += " " + k;
    throw SceneError(pointerOf(it.key()), msg);
  }
}

namespace {

// A bound as the errors print it: 0, 2, 1e+09.
std::string boundText(double bound) { return numberText(bound); }

// A value as the errors print it: integers as integers, numbers with six significant digits.
std::string valueText(const Parameter& p, double value) {
  return p.type == ParameterType::kInteger ? std::to_string(static_cast<int>(value))
                                           : numberText(value);
}

bool belowMinimum(const ParameterBound& b, double value) {
  return b.present && (b.open ? !(value > b.value) : !(value >= b.value));
}

bool aboveMaximum(const ParameterBound& b, double value) {
  return b.present && (b.open ? !(value < b.value) : !(value <= b.value));
}

}  // namespace

std::string keyOf(const Parameter& p) {
  const std::string pointer = p.pointer;
  return pointer.substr(pointer.rfind('/') + 1);
}

std::vector<std::string> optionsOf(const Parameter& p) {
  return std::vector<std::string>(p.options, p.options + p.option_count);
}

void checkRange(const Parameter& p, double value, const std::string& pointer) {
  const ParameterBound &lo = p.minimum, &hi = p.maximum;
  if (p.interval) {
    if (belowMinimum(lo, value) || aboveMaximum(hi, value))
      throw SceneError(pointer, std::string("must be within ") + (lo.open ? "(" : "[") +
                                    boundText(lo.value) + ", " + boundText(hi.value) +
                                    (hi.open ? ")" : "]") + p.note);
    return;
  }
  if (belowMinimum(lo, value))
    throw SceneError(pointer, std::string("must be ") + (lo.open ? "> " : ">= ") +
                                  boundText(lo.value) + " (got " + valueText(p, value) + ")");
  if (aboveMaximum(hi, value))
    throw SceneError(
        pointer, std::string("must be ") + (hi.open ? "< " : "<= ") + boundText(hi.value) + p.note);
}

}  // namespace bubblesim
