#pragma once

// Checked access to JSON input, apart from any schema: typed accessors whose every error
// names the value's JSON path and shows the offending value, objects that reject unknown
// fields, and a parser that rejects repeated keys (nlohmann::json would keep the last one
// silently). The scene schema (scene_reader.cc) is written with these.

#include <string>
#include <utility>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <ancf/input_error.h>

namespace ancf::json {

using Json = nlohmann::json;

// A view of a constant array of field or value names; an index into a value list is the
// matching enum value.
class Names {
 public:
  template <size_t N>
  constexpr Names(const char* const (&names)[N]) : begin_(names), end_(names + N) {}  // NOLINT: implicit by design
  constexpr const char* const* begin() const { return begin_; }
  constexpr const char* const* end() const { return end_; }

 private:
  const char* const* begin_;
  const char* const* end_;
};

template <typename Strings>
std::string Join(const Strings& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

// The offending value as JSON, cut short so that a misplaced object does not flood the
// message (never inside a UTF-8 sequence).
std::string Shown(const Json& value);
// "parent.key"; a key that is not plain printable text (a NUL, an escape sequence) is shown
// JSON-escaped and quoted, so that an error message is never cut short or able to drive the
// terminal.
std::string FieldPath(const std::string& parent, const std::string& key);
std::string ElementPath(const std::string& parent, size_t index);

double AsNumber(const Json& value, const std::string& path);
// Integral values written as 16.0 or 1e2 count: JSON numbers have no integer type.
int AsInteger(const Json& value, const std::string& path);
std::string AsString(const Json& value, const std::string& path);
Eigen::Vector2d AsVector(const Json& value, const std::string& path);
const Json& AsArray(const Json& value, const std::string& path);
// Index of `value` in `names`; `what` names the kind of value in the error.
int AsChoice(const Json& value, const std::string& path, const std::string& what, const Names& names);
void RequireAtLeast(int value, int minimum, const std::string& path);

// Parses `text`; a syntax error or nesting deeper than 64 levels throws InputError(source,
// ...) with line, column and reason; a repeated key, or a number literal that overflows a
// double or underflows it (written nonzero, read as 0 or a subnormal), InputError at the
// value's JSON path.
Json Parse(const std::string& text, const std::string& source);

// A JSON object at `path` whose fields must all be `known`; typed accessors name the field
// in every error. Accessors without a fallback are for required fields.
class Fields {
 public:
  Fields(const Json& json, std::string path, const Names& known) : json_(json), path_(std::move(path)) {
    if (!json_.is_object()) throw InputError(path_, "must be an object, got " + Shown(json_));
    for (const auto& item : json_.items()) {
      if (std::find(known.begin(), known.end(), item.key()) == known.end()) {
        throw InputError(PathOf(item.key()), "unknown field; known: " + Join(known));
      }
    }
  }

  const std::string& path() const { return path_; }
  std::string PathOf(const std::string& key) const { return FieldPath(path_, key); }
  bool Has(const std::string& key) const { return json_.contains(key); }

  const Json& Required(const std::string& key) const {
    const auto found = json_.find(key);
    if (found == json_.end()) throw InputError(PathOf(key), "required field missing");
    return *found;
  }

  // A field that this object, by its other fields, must not have.
  void Forbid(const std::string& key, const std::string& reason) const {
    if (Has(key)) throw InputError(PathOf(key), reason);
  }

  double Number(const std::string& key) const { return AsNumber(Required(key), PathOf(key)); }
  double Number(const std::string& key, double fallback) const { return Has(key) ? Number(key) : fallback; }
  int Integer(const std::string& key, int minimum) const {
    const int value = AsInteger(Required(key), PathOf(key));
    RequireAtLeast(value, minimum, PathOf(key));
    return value;
  }
  int Integer(const std::string& key, int minimum, int fallback) const {
    return Has(key) ? Integer(key, minimum) : fallback;
  }
  std::string String(const std::string& key) const { return AsString(Required(key), PathOf(key)); }
  std::string String(const std::string& key, const std::string& fallback) const {
    return Has(key) ? String(key) : fallback;
  }
  bool Bool(const std::string& key, bool fallback) const {
    if (!Has(key)) return fallback;
    const Json& value = Required(key);
    if (!value.is_boolean()) {
      throw InputError(PathOf(key), "must be true or false, got " + Shown(value));
    }
    return value.get<bool>();
  }
  Eigen::Vector2d Vector(const std::string& key) const { return AsVector(Required(key), PathOf(key)); }
  int Choice(const std::string& key, const Names& names) const {
    return AsChoice(Required(key), PathOf(key), key, names);
  }
  int Choice(const std::string& key, const Names& names, int fallback) const {
    return Has(key) ? Choice(key, names) : fallback;
  }
  // Calls visit(element, element's path) for each element of the optional array `key`.
  template <typename Visit>
  void ForEach(const std::string& key, Visit visit) const {
    if (!Has(key)) return;
    const Json& list = AsArray(Required(key), PathOf(key));
    for (size_t k = 0; k < list.size(); ++k) visit(list[k], ElementPath(PathOf(key), k));
  }

 private:
  const Json& json_;
  std::string path_;
};

}  // namespace ancf::json
