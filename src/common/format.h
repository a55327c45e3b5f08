#pragma once

// Numbers in messages: the shortest text that reads back as the same double (0.9, not
// 0.90000000000000002), so a message shows exactly the value that was given.

#include <cstdio>
#include <cstdlib>
#include <string>

namespace ancf {

inline std::string Show(double value) {
  char text[32];
  for (int digits = 15;; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (digits == 17 || std::strtod(text, nullptr) == value) return text;
  }
}

// A memory size for messages, in decimal units: "320 MB".
inline std::string ShowBytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB"};
  int k = 0;
  while (k < 4 && bytes >= 1000) {
    bytes /= 1000;
    ++k;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %s", bytes, units[k]);
  return text;
}

// Appends `warning` to the "; "-joined `warnings`; an empty one adds nothing.
inline void AppendWarning(std::string* warnings, const std::string& warning) {
  if (warning.empty()) return;
  if (!warnings->empty()) *warnings += "; ";
  *warnings += warning;
}

// `text` in double quotes, escaped as JSON escapes it (\", \\, \n, \u001b, ...), so a name
// in a message reads as the scene file wrote it and cannot drive the terminal.
inline std::string Quote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (u < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", u);
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace ancf
