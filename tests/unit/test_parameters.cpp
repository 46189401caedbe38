// core/scene/parameters.h against configs/schema/scene.schema.json and the parser: every default
// and range the table declares is the schema's, every schema property with a default or a range
// is in the table, and the parser resolves the table's defaults and enforces its ranges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/scene/json_object.h"
#include "core/scene/parameters.h"
#include "core/scene/scene_error.h"
#include "core/scene/scene_parser.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {
namespace {

using json = nlohmann::json;
using testing::errorPointer;

json readSchema() {
  std::ifstream in(std::string(BUBBLESIM_SOURCE_DIR) + "/configs/schema/scene.schema.json");
  return json::parse(in);
}

// What the schema says about the values at one JSON pointer ("*": any key or index).
struct SchemaFacts {
  std::vector<json> facts;  // the schema objects that apply there, $refs resolved
};

// Walks the schema's objects, arrays and their combinators, collecting per pointer the schema
// objects that constrain it. A $ref already on the path (a shape inside a union) ends the walk.
class SchemaWalker {
 public:
  explicit SchemaWalker(const json& schema) : schema_(schema) { walk(schema, ""); }
  const std::map<std::string, SchemaFacts>& facts() const { return facts_; }

 private:
  void walk(const json& node, const std::string& pointer) {
    if (!node.is_object()) return;
    facts_[pointer].facts.push_back(node);
    if (node.contains("$ref")) {
      const std::string ref = node["$ref"];
      if (stack_.count(ref)) return;
      stack_.insert(ref);
      walk(schema_.at(json::json_pointer(ref.substr(1))), pointer);
      stack_.erase(ref);
    }
    if (node.contains("properties"))
      for (auto it = node["properties"].begin(); it != node["properties"].end(); ++it)
        walk(it.value(), pointer + "/" + it.key());
    if (node.contains("additionalProperties")) walk(node["additionalProperties"], pointer + "/*");
    if (node.contains("items")) walk(node["items"], pointer + "/*");
    for (const char* list : {"allOf", "anyOf", "oneOf"})
      if (node.contains(list))
        for (const json& branch : node[list]) walk(branch, pointer);
    if (node.contains("then")) walk(node["then"], pointer);
    if (node.contains("else")) walk(node["else"], pointer);
  }

  const json& schema_;
  std::map<std::string, SchemaFacts> facts_;
  std::set<std::string> stack_;
};

std::vector<std::string> tokens(const std::string& pointer) {
  std::vector<std::string> out;
  std::size_t start = 1;
  while (start <= pointer.size()) {
    const std::size_t end = pointer.find('/', start);
    out.push_back(
        pointer.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

// Does the table's pointer (its "*" matching any token) cover the schema's?
bool covers(const std::string& table, const std::string& schema) {
  const std::vector<std::string> t = tokens(table), s = tokens(schema);
  if (t.size() != s.size()) return false;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] != "*" && t[i] != s[i]) return false;
  return true;
}

const Parameter* declarationOf(const std::string& schema_pointer) {
  for (const Parameter* p : kParameters)
    if (covers(p->pointer, schema_pointer)) return p;
  return nullptr;
}

// The one value the schema gives `keyword` at a pointer; null when none.
json keyword(const SchemaFacts& f, const char* name) {
  json value;
  for (const json& node : f.facts)
    if (node.contains(name)) {
      EXPECT_TRUE(value.is_null() || value == node[name]) << name << " given twice, differently";
      value = node[name];
    }
  return value;
}

bool constrains(const SchemaFacts& f) {
  for (const char* k : {"default", "minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"})
    if (!keyword(f, k).is_null()) return true;
  return false;
}

void expectBound(const ParameterBound& b, const SchemaFacts& f, const char* closed,
                 const char* open, const std::string& where) {
  const json c = keyword(f, closed), o = keyword(f, open);
  if (!b.present) {
    EXPECT_TRUE(c.is_null() && o.is_null()) << where << ": the schema has a bound the table lacks";
    return;
  }
  const json& given = b.open ? o : c;
  EXPECT_TRUE((b.open ? c : o).is_null()) << where << ": open and closed bounds disagree";
  ASSERT_TRUE(given.is_number()) << where << ": the schema lacks " << (b.open ? open : closed);
  EXPECT_EQ(given.get<double>(), b.value) << where << " " << (b.open ? open : closed);
}

// p's default as JSON (numbers compare by value, integer or not).
json defaultOf(const Parameter& p) {
  switch (p.type) {
    case ParameterType::kNumber:
    case ParameterType::kInteger:
      return p.number;
    case ParameterType::kBoolean:
      return p.number != 0.0;
    case ParameterType::kString:
      return p.text;
    case ParameterType::kArray:
      return json::array();
  }
  return nullptr;
}

void expectDefault(const Parameter& p, const SchemaFacts& f, const std::string& where) {
  const json d = keyword(f, "default");
  if (!p.has_default) {
    EXPECT_TRUE(d.is_null()) << where << ": the schema has a default the table lacks";
    return;
  }
  EXPECT_EQ(d, defaultOf(p)) << where;
  if (p.type == ParameterType::kInteger) {
    EXPECT_TRUE(d.is_number_integer()) << where;
  }
}

const char* schemaType(ParameterType t) {
  switch (t) {
    case ParameterType::kNumber:
      return "number";
    case ParameterType::kInteger:
      return "integer";
    case ParameterType::kBoolean:
      return "boolean";
    case ParameterType::kString:
      return "string";
    case ParameterType::kArray:
      return "array";
  }
  return "?";
}

}  // namespace

TEST(TestParameters, SchemaStatesEveryDefaultAndRangeOfTheTable) {
  const SchemaWalker walker(readSchema());
  for (const Parameter* p : kParameters) {
    SCOPED_TRACE(p->pointer);
    int places = 0;
    for (const auto& [pointer, facts] : walker.facts()) {
      if (!covers(p->pointer, pointer) || !constrains(facts)) continue;
      ++places;
      expectDefault(*p, facts, pointer);
      expectBound(p->minimum, facts, "minimum", "exclusiveMinimum", pointer);
      expectBound(p->maximum, facts, "maximum", "exclusiveMaximum", pointer);
      // A pointer may take several types (one resolution number or an array).
      std::set<std::string> types;
      for (const json& node : facts.facts)
        if (node.contains("type")) types.insert(node["type"].get<std::string>());
      EXPECT_TRUE(types.empty() || types.count(schemaType(p->type))) << pointer;
      const json options = keyword(facts, "enum");
      if (p->options != nullptr) {
        EXPECT_EQ(options, json(optionsOf(*p))) << pointer;
      }
    }
    EXPECT_GT(places, 0) << "the schema has no default or range for " << p->pointer;
  }
}

TEST(TestParameters, TableDeclaresEverySchemaDefaultAndRange) {
  const SchemaWalker walker(readSchema());
  for (const auto& [pointer, facts] : walker.facts()) {
    if (!constrains(facts)) continue;
    EXPECT_NE(declarationOf(pointer), nullptr)
        << pointer << " has a default or a range in the schema but not in core/scene/parameters.h";
  }
}

// A pointer of the table made concrete in `doc`: each "*" becomes the first key or index there
// ("" when there is none). The result need not be in `doc`.
std::string concrete(const std::string& pointer, const json& doc) {
  std::string out;
  const json* node = &doc;
  for (const std::string& t : tokens(pointer)) {
    std::string key = t;
    if (t == "*") {
      if (node != nullptr && node->is_array() && !node->empty())
        key = "0";
      else if (node != nullptr && node->is_object() && !node->empty())
        key = node->begin().key();
      else
        return "";
    }
    out += "/" + key;
    const json::json_pointer here(out);
    node = doc.contains(here) ? &doc.at(here) : nullptr;
  }
  return out;
}

// Scenes with every optional block the table reaches (velocity included).
std::vector<json> sampleScenes() {
  json two = testing::bubbleScene2D();
  two["velocity"] = {{"initial", json::object()}};
  return {two, testing::bathScene3D()};
}

TEST(TestParameters, ParserResolvesTheTableDefaults) {
  for (const json& doc : sampleScenes()) {
    const json resolved = parseScene(doc, "t").resolved;
    for (const Parameter* p : kParameters) {
      if (!p->has_default) continue;
      const std::string pointer = concrete(p->pointer, resolved);
      SCOPED_TRACE(pointer);
      if (pointer.empty() || !resolved.contains(json::json_pointer(pointer)) ||
          doc.contains(json::json_pointer(pointer)))
        continue;  // not in this scene, or given by it
      const json& v = resolved.at(json::json_pointer(pointer));
      EXPECT_EQ(v, defaultOf(*p));
      // The type decides the resolved text, so the hash: 24.0 for numbers, 48 for integers.
      if (p->type == ParameterType::kNumber) {
        EXPECT_TRUE(v.is_number_float());
      }
      if (p->type == ParameterType::kInteger) {
        EXPECT_TRUE(v.is_number_integer());
      }
    }
  }
  // The defaults the parser computes.
  const json two = parseScene(testing::bubbleScene2D(), "t").resolved;
  const json three = parseScene(testing::bathScene3D(), "t").resolved;
  EXPECT_EQ(two.at("/method/mlsls/particles_per_cell"_json_pointer), defaultParticlesPerCell(2));
  EXPECT_EQ(three.at("/method/mlsls/particles_per_cell"_json_pointer), defaultParticlesPerCell(3));
  EXPECT_EQ(two.at("/method/mlsls/removal_radius"_json_pointer), 0.0625);
  EXPECT_EQ(three.at("/method/mlsls/removal_radius"_json_pointer), 0.125);
  EXPECT_EQ(two.at("/method/mlsls/max_surface_offset"_json_pointer), 0.0);
  EXPECT_EQ(three.at("/method/mlsls/max_surface_offset"_json_pointer), 0.25);
}

// Each bound: the value just outside is rejected at the key's pointer, a closed bound itself
// is accepted (but for resolutions and sizes: one axis alone would give non-cubic cells).
TEST(TestParameters, ParserEnforcesTheTableRanges) {
  for (const json& scene : sampleScenes()) {
    const json resolved = parseScene(scene, "t").resolved;
    for (const Parameter* p : kParameters) {
      const std::string pointer = concrete(p->pointer, resolved);
      if (pointer.empty() || !resolved.contains(json::json_pointer(pointer)) ||
          !resolved.at(json::json_pointer(pointer)).is_number())
        continue;  // a single resolution number is resolved to an array
      SCOPED_TRACE(pointer);
      const bool integer = p->type == ParameterType::kInteger;
      const double inf = std::numeric_limits<double>::infinity();
      for (int side = 0; side < 2; ++side) {
        const ParameterBound& b = side == 0 ? p->minimum : p->maximum;
        if (!b.present) continue;
        const double outward = side == 0 ? -inf : inf;
        const double outside =
            b.open ? b.value
                   : (integer ? b.value + (side == 0 ? -1 : 1) : std::nextafter(b.value, outward));
        json bad = resolved;
        bad[json::json_pointer(pointer)] = outside;
        EXPECT_EQ(errorPointer(bad), pointer) << "accepted " << outside;
        if (!b.open && pointer.rfind("/domain/resolution", 0) != 0 &&
            pointer.rfind("/domain/size", 0) != 0) {
          json good = resolved;
          if (integer)
            good[json::json_pointer(pointer)] = static_cast<long long>(b.value);
          else
            good[json::json_pointer(pointer)] = b.value;
          EXPECT_EQ(errorPointer(good), "") << "rejected " << b.value;
        }
      }
    }
  }
}

// The range as docs/scene-format.md writes it: "> 0", "≥ 1", "(0, 2]", [3, 8]" or the options;
// the integer limit is not written.
std::string docsRange(const Parameter& p) {
  if (p.options != nullptr) {
    std::string out;
    for (const std::string& o : optionsOf(p)) out += (out.empty() ? "`\"" : ", `\"") + o + "\"`";
    return out;
  }
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return std::string(text);
  };
  const bool has_max = p.maximum.present && p.maximum.value != kIntegerLimit;
  if (!p.minimum.present) return "";
  if (!has_max) return (p.minimum.open ? "> " : "≥ ") + number(p.minimum.value);
  return (p.minimum.open ? "(" : "[") + number(p.minimum.value) + ", " + number(p.maximum.value) +
         (p.maximum.open ? ")" : "]");
}

std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The rows of the key tables of docs/scene-format.md's sections that list parameters one by one.
TEST(TestParameters, DocsStateTheTableDefaultsAndRanges) {
  const std::map<std::string, std::string> sections = {{"## Top level", ""},
                                                       {"## time", "/time"},
                                                       {"## phases", "/phases/*"},
                                                       {"## output", "/output"},
                                                       {"## method", "/method"}};
  std::ifstream in(std::string(BUBBLESIM_SOURCE_DIR) + "/docs/scene-format.md");
  ASSERT_TRUE(in);
  std::string line, prefix;
  bool in_section = false, range_column = false;
  std::set<std::string> documented;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      const auto it = sections.find(line);
      in_section = it != sections.end();
      if (in_section) prefix = it->second;
      continue;
    }
    if (!in_section) continue;
    if (line.rfind("| key |", 0) == 0) range_column = line.find("| range |") != std::string::npos;
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(trimmed(cell));
    if (cells.size() < 5) continue;
    std::string key = cells[1].substr(1, cells[1].size() - 2);
    for (char& c : key)
      if (c == '.') c = '/';
    const std::string pointer = prefix + "/" + key;
    const Parameter* p = nullptr;
    for (const Parameter* q : kParameters)
      if (pointer == q->pointer) p = q;
    if (p == nullptr) continue;
    SCOPED_TRACE(pointer);
    documented.insert(pointer);
    const std::string& given = cells[3];
    if (p->has_default) {
      ASSERT_TRUE(given.size() > 2 && given.front() == '`' && given.back() == '`') << given;
      EXPECT_EQ(json::parse(given.substr(1, given.size() - 2)), defaultOf(*p)) << given;
    }
    const std::string range = docsRange(*p);
    if (range_column) {
      EXPECT_EQ(cells[4], range);
    } else if (!range.empty() && p->options == nullptr) {  // "integer ≥ 0"
      EXPECT_EQ(cells[2].substr(cells[2].size() - std::min(cells[2].size(), range.size() + 1)),
                " " + range);
    }
  }
  for (const Parameter* p : kParameters) {
    const std::string pointer = p->pointer;
    const bool listed = tokens(pointer).size() == 1 || pointer.rfind("/time/", 0) == 0 ||
                        pointer.rfind("/phases/", 0) == 0 || pointer.rfind("/output/", 0) == 0 ||
                        pointer.rfind("/method/", 0) == 0;
    if (listed) {
      EXPECT_TRUE(documented.count(pointer)) << pointer << " is not in the docs' tables";
    }
  }
}

}  // namespace bubblesim
