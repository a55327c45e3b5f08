#include "io/json_fields.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <set>
#include <vector>

#include "common/format.h"

namespace ancf::json {
namespace {

// nlohmann::json keeps the last of repeated keys without a word; a repeated field is nearly
// always a mistake (its first value silently ignored), so parse events are followed to know
// each key's path and repeats are rejected.
class RepeatedKeyCheck {
 public:
  void Event(Json::parse_event_t event, const Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start: Open(true); break;
      case Json::parse_event_t::array_start: Open(false); break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end: open_.pop_back(); break;
      case Json::parse_event_t::key: {
        Container& object = open_.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second) {
          throw InputError(FieldPath(object.path, object.key), "field given twice");
        }
        break;
      }
      case Json::parse_event_t::value:
        NextPath();  // counts the array element
        break;
    }
  }

 private:
  struct Container {
    std::string path;
    bool is_object = false;
    std::string key;             // objects: the key being read
    std::set<std::string> keys;  // objects: keys seen so far
    size_t next_index = 0;       // arrays
  };

  void Open(bool is_object) {
    Container container;
    container.path = NextPath();
    container.is_object = is_object;
    open_.push_back(std::move(container));
  }

  // Path of the value that starts now.
  std::string NextPath() {
    if (open_.empty()) return "";
    Container& parent = open_.back();
    if (parent.is_object) return FieldPath(parent.path, parent.key);
    return ElementPath(parent.path, parent.next_index++);
  }

  std::vector<Container> open_;
};

}  // namespace

std::string Shown(const Json& value) {
  constexpr size_t kMaxChars = 60;
  std::string text = value.dump();
  if (text.size() <= kMaxChars) return text;
  size_t cut = kMaxChars;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "...";
}

std::string FieldPath(const std::string& parent, const std::string& key) {
  const bool plain = std::all_of(key.begin(), key.end(), [](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return u >= 0x20 && u != 0x7f;
  });
  const std::string shown = plain ? key : Json(key).dump();
  return parent.empty() ? shown : parent + "." + shown;
}

std::string ElementPath(const std::string& parent, size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

double AsNumber(const Json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "must be a number, got " + Shown(value));
  return value.get<double>();
}

int AsInteger(const Json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "must be an integer, got " + Shown(value));
  const double x = value.get<double>();
  if (x != std::floor(x)) throw InputError(path, "must be an integer, got " + Shown(value));
  if (x < INT_MIN || x > INT_MAX) throw InputError(path, "out of range, got " + Shown(value));
  return static_cast<int>(x);
}

std::string AsString(const Json& value, const std::string& path) {
  if (!value.is_string()) throw InputError(path, "must be a string, got " + Shown(value));
  return value.get<std::string>();
}

Eigen::Vector2d AsVector(const Json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
    throw InputError(path, "must be an array of 2 numbers, got " + Shown(value));
  }
  return Eigen::Vector2d(value[0].get<double>(), value[1].get<double>());
}

const Json& AsArray(const Json& value, const std::string& path) {
  if (!value.is_array()) throw InputError(path, "must be an array, got " + Shown(value));
  return value;
}

int AsChoice(const Json& value, const std::string& path, const std::string& what, const Names& names) {
  const std::string text = AsString(value, path);
  const auto found = std::find(names.begin(), names.end(), text);
  if (found == names.end()) {
    throw InputError(path, "unknown " + what + " " + Shown(value) + "; known: " + Join(names));
  }
  return static_cast<int>(found - names.begin());
}

void RequireAtLeast(int value, int minimum, const std::string& path) {
  if (value < minimum) {
    throw InputError(path, "must be >= " + std::to_string(minimum) + ", got " + std::to_string(value));
  }
}

Json Parse(const std::string& text, const std::string& source) {
  // Scenes nest a few levels; a limit keeps hostile input from costing O(depth^2) in the
  // paths the repeated-key check builds.
  constexpr int kMaxDepth = 64;
  RepeatedKeyCheck check;
  try {
    return Json::parse(text, [&check, &source](int depth, Json::parse_event_t event, Json& parsed) {
      if (depth > kMaxDepth) {
        throw InputError(source, "nested deeper than " + std::to_string(kMaxDepth) + " levels: not a scene");
      }
      check.Event(event, parsed);
      return true;
    });
  } catch (const Json::exception& error) {
    // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep line, column and reason.
    const std::string what = error.what();
    const size_t tag_end = what.find("] ");
    throw InputError(source, tag_end == std::string::npos ? what : what.substr(tag_end + 2));
  }
}

}  // namespace ancf::json
