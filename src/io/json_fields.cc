#include "io/json_fields.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "common/format.h"

namespace ancf::json {
namespace {

// One pass over the text's parse events (nlohmann's SAX interface), following each value's
// JSON path, before the text is parsed into a Json: it refuses
//  - repeated keys: nlohmann::json keeps the last one without a word, and a repeated field is
//    nearly always a mistake (its first value silently ignored);
//  - nesting deeper than kMaxDepth: scenes nest a few levels, and hostile input would cost
//    O(depth^2) in the paths;
//  - number literals a double cannot hold: 1e400 (nlohmann refuses it, without a path) and
//    1e-400 or 1e-310, written nonzero but read as 0 or a subnormal that has lost digits.
class SceneCheck {
 public:
  using string_t = std::string;
  static constexpr size_t kMaxDepth = 64;

  explicit SceneCheck(const std::string& source) : source_(source) {}

  bool null() { return Value(); }
  bool boolean(bool) { return Value(); }
  bool number_integer(Json::number_integer_t) { return Value(); }
  bool number_unsigned(Json::number_unsigned_t) { return Value(); }
  bool number_float(double value, const std::string& text) {
    const std::string path = PathOrSource(NextPath());
    const bool written_nonzero = text.find_first_of("123456789") < text.find_first_of("eE");
    if (written_nonzero && !(std::abs(value) >= std::numeric_limits<double>::min())) {
      throw InputError(path, "the number " + text + " underflows a double (nonzero, below " +
                                 Show(std::numeric_limits<double>::min()) + " in magnitude)");
    }
    return Depth();
  }
  bool string(std::string&) { return Value(); }
  bool binary(Json::binary_t&) { return Value(); }
  bool start_object(size_t) { return Open(true); }
  bool start_array(size_t) { return Open(false); }
  bool end_object() { return Close(); }
  bool end_array() { return Close(); }
  bool key(std::string& key) {
    Depth();
    Container& object = open_.back();
    object.key = key;
    if (!object.keys.insert(object.key).second)
      throw InputError(FieldPath(object.path, object.key), "field given twice");
    return true;
  }
  // nlohmann's own errors (syntax, number overflow 406) go to Parse's handler, an overflowing
  // number with its path.
  bool parse_error(size_t, const std::string& token, const nlohmann::detail::exception& error) {
    if (error.id == 406) {
      throw InputError(PathOrSource(NextPath()), "the number " + token + " overflows a double (beyond " +
                                                     Show(std::numeric_limits<double>::max()) + " in magnitude)");
    }
    throw error;
  }

 private:
  struct Container {
    std::string path;
    bool is_object = false;
    std::string key;             // objects: the key being read
    std::set<std::string> keys;  // objects: keys seen so far
    size_t next_index = 0;       // arrays
  };

  bool Depth() const {
    if (open_.size() > kMaxDepth) {
      throw InputError(source_, "nested deeper than " + std::to_string(kMaxDepth) + " levels: not a scene");
    }
    return true;
  }
  bool Value() {
    NextPath();  // counts the array element
    return Depth();
  }
  bool Open(bool is_object) {
    Depth();
    Container container;
    container.path = NextPath();
    container.is_object = is_object;
    open_.push_back(std::move(container));
    return true;
  }
  bool Close() {
    open_.pop_back();
    return true;
  }

  // Path of the value that starts now.
  std::string NextPath() {
    if (open_.empty()) return "";
    Container& parent = open_.back();
    if (parent.is_object) return FieldPath(parent.path, parent.key);
    return ElementPath(parent.path, parent.next_index++);
  }
  std::string PathOrSource(const std::string& path) const { return path.empty() ? source_ : path; }

  const std::string& source_;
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
  try {
    SceneCheck check(source);
    Json::sax_parse(text, &check);
    return Json::parse(text);
  } catch (const Json::exception& error) {
    // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep line, column and reason.
    const std::string what = error.what();
    const size_t tag_end = what.find("] ");
    throw InputError(source, tag_end == std::string::npos ? what : what.substr(tag_end + 2));
  }
}

}  // namespace ancf::json
