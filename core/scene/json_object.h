// \brief Checked reading of one JSON object of a scene: typed getters that name the JSON pointer
// in every error, defaults written back into the document (so the parsed document becomes the
// resolved scene), and detection of unknown keys with a did-you-mean suggestion.
#pragma once

#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scene/parameters.h"

namespace bubblesim {

class JsonObject {
 public:
  using json = nlohmann::json;

  // `node` must be an object (else SceneError at `pointer`); it is edited in place.
  JsonObject(json& node, std::string pointer);

  const std::string& pointer() const { return pointer_; }
  std::string pointerOf(const std::string& key) const;
  bool has(const std::string& key) const;

  double number(const std::string& key);                   // required
  double number(const std::string& key, double fallback);  // optional
  int integer(const std::string& key);
  int integer(const std::string& key, int fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  // One of `options`; misspellings get a did-you-mean. Without a fallback the key is required.
  std::string choice(const std::string& key, const std::vector<std::string>& options);
  std::string choice(const std::string& key, const std::vector<std::string>& options,
                     const std::string& fallback);
  // An array of exactly `count` numbers.
  std::vector<double> numbers(const std::string& key, int count);
  std::vector<double> numbers(const std::string& key, int count,
                              const std::vector<double>& fallback);

  // The key at the end of `p.pointer`, with p's default (when it has one; else the key is
  // required) and range; a string with options is a choice. The `fallback` overloads are for
  // the defaults the parser computes (p.has_default is false).
  double number(const Parameter& p);
  double number(const Parameter& p, double fallback);
  int integer(const Parameter& p);
  int integer(const Parameter& p, int fallback);
  bool boolean(const Parameter& p);
  std::string string(const Parameter& p);

  // A nested object; optional ones are created empty so that their defaults are resolved too.
  JsonObject object(const std::string& key);
  JsonObject optionalObject(const std::string& key);
  // An array (elements are read by the caller with pointerOf(key) + "/i"); an optional one
  // that is missing is created empty.
  json& array(const std::string& key, bool required = true);
  // Accepts `key` without reading it (e.g. "$schema" for editors).
  void allow(const std::string& key) { markKnown(key); }
  json& raw(const std::string& key);  // marks the key as known

  // Throws on the first key that no getter asked for.
  void rejectUnknownKeys() const;

 private:
  json& member(const std::string& key);                    // required
  double inRange(const Parameter& p, double value) const;  // checkRange at p's key
  void markKnown(const std::string& key) { known_.insert(key); }

  json* node_;
  std::string pointer_;
  std::set<std::string> known_;
};

// Throws unless `value` is within p's range; the error names `pointer`.
void checkRange(const Parameter& p, double value, const std::string& pointer);
// The last token of p.pointer: its key in the enclosing object.
std::string keyOf(const Parameter& p);
// p's allowed values (empty: any).
std::vector<std::string> optionsOf(const Parameter& p);

// Nearest candidate by edit distance, or "" when none is close.
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace bubblesim
